/* Bare-metal start-up for QEMU's mps2-an386 (Cortex-M4F), newlib + semihosting: FPU, data,
 * bss, semihosting, then the application's pil_run (firmware/loop.c for the controller PIL,
 * firmware/rig_pil.c for the rig loop, the drivers of studies/bench for the counts). */
#include <stdint.h>
#include <stdlib.h>

extern uint32_t __stack_top, __data_load, __data_start, __data_end, __bss_start__, __bss_end__;
extern void initialise_monitor_handles(void);
extern void __libc_init_array(void);
extern int pil_run(void);

void Reset_Handler(void);
static void Fault_Handler(void) { for (;;) { } }

/* Defaults an application replaces by defining its own: the "STACK ..." line of
   stack_probe.c, and the SysTick interrupt (rig_timer_arm.c: the rig loop's 1 kHz tick). */
__attribute__((weak)) void stack_probe_report(void) { }
__attribute__((weak)) void SysTick_Handler(void) { for (;;) { } }

/* -nostartfiles drops crti/crtn: newlib's __libc_init_array / exit still call these. */
void _init(void) { }
void _fini(void) { }

/* Initial stack pointer, then reset, NMI, HardFault, MemManage, BusFault, UsageFault,
   four reserved, SVCall, DebugMonitor, reserved, PendSV and SysTick (entry 15). */
__attribute__((section(".vectors"), used))
static void (*const vectors[16])(void) = {
    (void (*)(void))(uintptr_t)&__stack_top, Reset_Handler,
    Fault_Handler, Fault_Handler, Fault_Handler, Fault_Handler, Fault_Handler,
    0, 0, 0, 0, Fault_Handler, Fault_Handler, 0, Fault_Handler, SysTick_Handler,
};

#define CPACR (*(volatile uint32_t *)0xE000ED88u)

void Reset_Handler(void)
{
    /* FPU first: CP10 and CP11 full access, before any float instruction. */
    CPACR |= 0xFu << 20;
    __asm volatile("dsb\n\tisb" ::: "memory");

    uint32_t *src = &__data_load;
    for (uint32_t *dst = &__data_start; dst < &__data_end;)
        *dst++ = *src++;
    for (uint32_t *dst = &__bss_start__; dst < &__bss_end__;)
        *dst++ = 0;

    initialise_monitor_handles();   /* semihosting stdout, before the first printf */
    __libc_init_array();
    stack_probe_report();           /* "STACK ..." line, where stack_probe.c is linked */
    exit(pil_run() == 0 ? 0 : 1);   /* SYS_EXIT ends QEMU */
}
