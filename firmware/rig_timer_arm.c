/* SysTick at 1 kHz on the mps2-an386 (core clock 25 MHz) drives the rig tick. The
 * SysTick handler is entry 15 of startup.c's vector table. */
#include "rig_timer.h"

#define SYST_CSR (*(volatile uint32_t *)0xE000E010u)
#define SYST_RVR (*(volatile uint32_t *)0xE000E014u)
#define SYST_CVR (*(volatile uint32_t *)0xE000E018u)
#define CORE_HZ 25000000u
#define TICK_HZ 1000u

static rig_tick_fn tick_fn;
static volatile uint32_t armed, done, overruns;

void SysTick_Handler(void)
{
    if (!armed) {            /* the simulation is still stepping: this period is lost */
        ++overruns;
        return;
    }
    armed = 0;
    tick_fn();
    done = 1;
}

void rig_timer_start(rig_tick_fn fn)
{
    tick_fn = fn;
    armed = done = overruns = 0;
    SYST_RVR = CORE_HZ / TICK_HZ - 1u;
    SYST_CVR = 0u;
    SYST_CSR = 7u;           /* processor clock, interrupt, enable */
}

void rig_timer_wait(void)
{
    done = 0;
    armed = 1;
    while (!done)
        __asm volatile("wfi");
}

void rig_timer_stop(void) { SYST_CSR = 0u; }
uint32_t rig_timer_overruns(void) { return overruns; }
