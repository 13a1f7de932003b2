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
STACK_SIZE = 8K;
INCLUDE sections.ld
