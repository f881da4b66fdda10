/* QEMU mps2-an386 (Cortex-M4F): code in ZBT SSRAM1 at 0, data in SSRAM2/3. */
MEMORY
{
    CODE (rx)  : ORIGIN = 0x00000000, LENGTH = 4M
    RAM  (rwx) : ORIGIN = 0x20000000, LENGTH = 4M
}

ENTRY(Reset_Handler)
__stack_top = ORIGIN(RAM) + LENGTH(RAM);

SECTIONS
{
    .text : {
        KEEP(*(.vectors))           /* vector table at address 0 */
        *(.text*)
        *(.rodata*)
        KEEP(*(.init)) KEEP(*(.fini))
        . = ALIGN(4);
    } > CODE

    .ARM.exidx : { *(.ARM.exidx* .gnu.linkonce.armexidx.*) } > CODE

    .init_array : {
        __init_array_start = .; KEEP(*(SORT(.init_array.*))) KEEP(*(.init_array)); __init_array_end = .;
        __preinit_array_start = .; __preinit_array_end = .;
        __fini_array_start = .; __fini_array_end = .;
    } > CODE

    __data_load = .;
    .data : AT(__data_load) {
        __data_start = .;
        *(.data*)
        . = ALIGN(4);
        __data_end = .;
    } > RAM

    .bss (NOLOAD) : {
        __bss_start__ = .;
        *(.bss*) *(COMMON)
        . = ALIGN(8);
        __bss_end__ = .;
    } > RAM

    end = .;                        /* heap start for newlib's _sbrk (printf buffers) */
    _end = .;
}
