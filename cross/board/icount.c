#include "icount.h"

#ifndef BOARD_CPU_HZ
#error "BOARD_CPU_HZ: the emulated machine's processor clock (cross/meson.build sets it per board)"
#endif

#define SYST_CSR (*(volatile uint32_t *)0xE000E010u)
#define SYST_RVR (*(volatile uint32_t *)0xE000E014u)
#define SYST_CVR (*(volatile uint32_t *)0xE000E018u)

enum { RELOAD = 0xFFFFFF };
static volatile uint32_t wraps;

void SysTick_Handler(void) { wraps++; }

void icount_start(void) {
  SYST_RVR = RELOAD;
  SYST_CVR = 0;
  SYST_CSR = 7u; /* enable, interrupt, processor clock */
}

uint64_t icount_now(void) {
  uint32_t w, v;
  do { /* a wrap between the two reads: read again */
    w = wraps;
    v = SYST_CVR;
  } while (w != wraps);
  uint64_t ticks = (uint64_t)w * (RELOAD + 1u) + (RELOAD - v);
  return ticks * 1000000000u / BOARD_CPU_HZ;
}
