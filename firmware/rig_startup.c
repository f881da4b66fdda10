/* Bare-metal start-up of the rig loop on QEMU's mps2-an386 (Cortex-M4F): FPU, data,
 * bss, semihosting, then rig_pil_run; the vector table includes SysTick (entry 15). */
#include <stdint.h>
#include <stdlib.h>

extern uint32_t __stack_top, __data_load, __data_start, __data_end, __bss_start__, __bss_end__;
extern void initialise_monitor_handles(void);
extern void __libc_init_array(void);
extern int rig_pil_run(void);
extern void SysTick_Handler(void);

void Reset_Handler(void);
static void Fault_Handler(void) { for (;;) { } }

void _init(void) { }
void _fini(void) { }

__attribute__((section(".vectors"), used))
static void (*const vectors[16])(void) = {
    (void (*)(void))(uintptr_t)&__stack_top, Reset_Handler,
    Fault_Handler, Fault_Handler, Fault_Handler, Fault_Handler, Fault_Handler,
    0, 0, 0, 0, Fault_Handler, Fault_Handler, 0, Fault_Handler, SysTick_Handler,
};

#define CPACR (*(volatile uint32_t *)0xE000ED88u)

void Reset_Handler(void)
{
    CPACR |= 0xFu << 20;     /* FPU before any float instruction */
    __asm volatile("dsb\n\tisb" ::: "memory");
    uint32_t *src = &__data_load;
    for (uint32_t *dst = &__data_start; dst < &__data_end;)
        *dst++ = *src++;
    for (uint32_t *dst = &__bss_start__; dst < &__bss_end__;)
        *dst++ = 0;
    initialise_monitor_handles();
    __libc_init_array();
    exit(rig_pil_run() == 0 ? 0 : 1);
}
