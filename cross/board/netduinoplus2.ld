/* netduinoplus2 (STM32F405, QEMU hw/arm/stm32f405_soc.c): 1 MiB of flash at
 * 0x08000000 (aliased at 0, where the core reads the vectors) and 192 KiB
 * of contiguous SRAM at 0x20000000, no CCM. The real part has 128 KiB of
 * SRAM there (the camera's DMA reaches it) and 64 KiB of CCM at 0x10000000
 * (the core only: stm32f405.ld). This QEMU-only layout keeps that split, the
 * CCM region placed right above the SRAM, so that the image of the real
 * part's layout runs under QEMU. */
MEMORY
{
  FLASH (rx) : ORIGIN = 0x08000000, LENGTH = 1M
  RAM (rwx)  : ORIGIN = 0x20000000, LENGTH = 128K
  CCM (rw)   : ORIGIN = 0x20020000, LENGTH = 64K
}
INCLUDE stm32f405-layout.ld
