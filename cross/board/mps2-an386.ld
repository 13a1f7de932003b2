/* mps2-an386 (Cortex-M4, QEMU hw/arm/mps2.c): 4 MiB ZBT SSRAM1 at 0 holds
 * the image (QEMU loads it there like flash), 4 MiB SSRAM2/3 at 0x20000000
 * is the RAM. Room for the checksum suite (about 2.5 MB). */
MEMORY
{
  FLASH (rx) : ORIGIN = 0x00000000, LENGTH = 4M
  RAM (rwx)  : ORIGIN = 0x20000000, LENGTH = 4M
}
REGION_ALIAS("CCM", RAM);
REGION_ALIAS("STACK", RAM);
STACK_SIZE = 64K;
HEAP_MIN = 0;
INCLUDE sections.ld
