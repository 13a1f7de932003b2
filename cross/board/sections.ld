/* Sections of every board image (INCLUDEd by the board's script, which
 * defines the regions FLASH, RAM and CCM, STACK (an alias of RAM or CCM),
 * STACK_SIZE and HEAP_MIN). Overflowing a region fails the link. Section
 * .ccm (zeroed at reset, like .bss) is for what the core alone touches. */
ENTRY(Reset_Handler)

SECTIONS
{
  .text : {
    KEEP(*(.isr_vector))
    *(.text .text.*)
    *(.rodata .rodata.*)
    KEEP(*(.init)) KEEP(*(.fini))
    . = ALIGN(4);
    __preinit_array_start = .; KEEP(*(.preinit_array)) __preinit_array_end = .;
    __init_array_start = .; KEEP(*(SORT(.init_array.*))) KEEP(*(.init_array)) __init_array_end = .;
    __fini_array_start = .; KEEP(*(SORT(.fini_array.*))) KEEP(*(.fini_array)) __fini_array_end = .;
  } > FLASH
  .ARM.exidx : { *(.ARM.exidx* .gnu.linkonce.armexidx.*) } > FLASH

  .data : ALIGN(4) {
    __data_start = .;
    *(.data .data.*)
    . = ALIGN(4);
    __data_end = .;
  } > RAM AT > FLASH
  __data_load = LOADADDR(.data);

  .bss (NOLOAD) : ALIGN(8) {
    __bss_start = .;
    *(.bss .bss.* COMMON)
    . = ALIGN(8);
    __bss_end = .;
  } > RAM

  .ccm (NOLOAD) : ALIGN(8) {
    __ccm_start = .;
    *(.ccm .ccm.*)
    . = ALIGN(8);
    __ccm_end = .;
  } > CCM

  /* The stack reserve in STACK (right above .bss or .ccm, so that
   * --print-memory-usage counts it); the heap (newlib's malloc, test
   * harness only) is what is left of RAM above .bss and the stack, at
   * least HEAP_MIN bytes. */
  .stack (NOLOAD) : ALIGN(8) { . = . + STACK_SIZE; } > STACK
  __stack_bottom = ADDR(.stack);
  __stack_top = ADDR(.stack) + SIZEOF(.stack);
  .heap (NOLOAD) : ALIGN(8) { __heap_start = .; . = . + HEAP_MIN; } > RAM
  __heap_end = ORIGIN(RAM) + LENGTH(RAM);
}
