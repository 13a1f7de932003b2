/* STM32F405 (RM0090 §2.3.1, memory map): 1 MiB of flash at 0x08000000,
 * 112 + 16 KiB of SRAM at 0x20000000 that the DMA controllers reach, and
 * 64 KiB of core-coupled memory (CCM) at 0x10000000 that only the core
 * reaches. Linked to check that an image fits the real part (QEMU has no
 * CCM: netduinoplus2.ld is the same layout it can run). */
MEMORY
{
  FLASH (rx) : ORIGIN = 0x08000000, LENGTH = 1M
  RAM (rwx)  : ORIGIN = 0x20000000, LENGTH = 128K
  CCM (rw)   : ORIGIN = 0x10000000, LENGTH = 64K
}
INCLUDE stm32f405-layout.ld
