/* netduinoplus2 (STM32F405, QEMU hw/arm/stm32f405_soc.c): 1 MiB of flash at
 * 0x08000000 (aliased at 0, where the core reads the vectors) and 192 KiB
 * of contiguous SRAM at 0x20000000, no CCM. The regions keep the real
 * part's split: 128 KiB of SRAM (the camera's DMA reaches it) and 64 KiB of
 * CCM (the core only), which QEMU lacks, so this QEMU-only layout puts CCM
 * right above the SRAM; on the part its ORIGIN is 0x10000000. */
MEMORY
{
  FLASH (rx) : ORIGIN = 0x08000000, LENGTH = 1M
  RAM (rwx)  : ORIGIN = 0x20000000, LENGTH = 128K
  CCM (rw)   : ORIGIN = 0x20020000, LENGTH = 64K
}
/* The experiment-1 replay (test/agent_replay.c, the state in flash) uses
 * 13,468 bytes of stack (measured by painting the stack before the run):
 * the earlier 8 KiB let it run into the top of .bss, newlib's malloc
 * variables and the replay's structs, and passed by luck of the layout. */
STACK_SIZE = 16K;
INCLUDE sections.ld
