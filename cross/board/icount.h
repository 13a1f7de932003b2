/* Instructions executed, read from SysTick. Under QEMU's -icount shift=0
 * one instruction takes one nanosecond of virtual time, and SysTick on the
 * processor clock (BOARD_CPU_HZ: the machine's, 25 MHz on mps2-an386,
 * 168 MHz on netduinoplus2) ticks BOARD_CPU_HZ / 1e9 times per instruction.
 * The 24-bit counter's wraps are counted in its interrupt. Resolution:
 * 1e9 / BOARD_CPU_HZ instructions (40 on mps2-an386, 6 on netduinoplus2).
 * Without -icount the figures are host time and mean nothing. */
#ifndef IDRA_BOARD_ICOUNT_H
#define IDRA_BOARD_ICOUNT_H

#include <stdint.h>

/* Starts SysTick free-running on the processor clock (done by reset). */
void icount_start(void);

/* Instructions since icount_start. */
uint64_t icount_now(void);

void SysTick_Handler(void);

#endif
