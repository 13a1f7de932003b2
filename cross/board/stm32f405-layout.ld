/* What goes where on an STM32F405 (stm32f405.ld, and netduinoplus2.ld under
 * QEMU): the SRAM keeps what a DMA writes (the camera's frames) and .data,
 * .bss and the heap; the CCM keeps .ccm and the stack, which no DMA needs.
 * The experiment-1 replay's stack peaks at 8,428 bytes (painted,
 * stack_paint.h), at init (idra_agent_bytes' copy of the module table is
 * 5 KiB of it); the steps take 1,400. The heap takes the harness's files
 * (newlib's FILE and buffer, the expected JSON). */
REGION_ALIAS("STACK", CCM);
STACK_SIZE = 12K;
HEAP_MIN = 2K;
INCLUDE sections.ld
