/* The lockstep timer of the UART target (rig_timer.h): each wait pends the SysTick
 * exception (ICSR.PENDSTSET), so the tick runs in interrupt context exactly once per line,
 * with SysTick's counter itself stopped. Entry 15 of startup.c's vector table. */
#include "rig_timer.h"

#define ICSR (*(volatile uint32_t *)0xE000ED04u)
#define PENDSTSET (1u << 26)

static rig_tick_fn tick_fn;
static volatile uint32_t done;

void SysTick_Handler(void)
{
    if (tick_fn != 0) {
        tick_fn();
    }
    done = 1u;
}

void rig_timer_start(rig_tick_fn fn) { tick_fn = fn; }

void rig_timer_wait(void)
{
    done = 0u;
    ICSR = PENDSTSET;
    __asm volatile("dsb\n\tisb" ::: "memory");
    while (done == 0u) {
    }
}

void rig_timer_stop(void) { tick_fn = 0; }
uint32_t rig_timer_overruns(void) { return 0u; }
