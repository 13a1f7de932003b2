/* What goes where on an STM32F405 (stm32f405.ld, and netduinoplus2.ld under
 * QEMU): the SRAM keeps what a DMA writes (the camera's frames) and .data,
 * .bss and the heap; the CCM keeps .ccm and the stack, which no DMA needs.
 * The experiment-1 replay's stack peaks at 3,540 bytes at init and 976
 * during the steps (painted, stack_paint.h). The heap takes the harness's
 * files (newlib's FILE and buffer, the expected JSON). */
REGION_ALIAS("STACK", CCM);
STACK_SIZE = 8K;
HEAP_MIN = 4K;
INCLUDE sections.ld
