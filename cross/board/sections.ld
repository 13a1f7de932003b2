/* Sections of every board image (INCLUDEd by the board's script, which
 * defines the regions FLASH, RAM and CCM, and STACK_SIZE). Overflowing a
 * region fails the link. Section .ccm (zeroed at reset, like .bss) is for
 * what the core alone touches. */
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

  /* The stack right above .bss (what --print-memory-usage counts is then
   * .data + .bss + stack); the heap (newlib's malloc, test harness only)
   * is what is left of RAM above it. */
  .stack (NOLOAD) : ALIGN(8) { . = . + STACK_SIZE; } > RAM
  __stack_bottom = ADDR(.stack);
  __stack_top = ADDR(.stack) + SIZEOF(.stack);
  __heap_start = __stack_top;
  __heap_end = ORIGIN(RAM) + LENGTH(RAM);
}
