#include "stack_paint.h"

#include <stdint.h>

#define STACK_PATTERN 0xA5A5A5A5u

extern uint32_t __stack_bottom[], __stack_top[];

void stack_paint(void) {
  uint32_t *sp;
  __asm__ volatile("mov %0, sp" : "=r"(sp));
  /* 64 bytes of margin: this function's own frame and its caller's */
  for (uint32_t *p = __stack_bottom; p < sp - 16; p++) *p = STACK_PATTERN;
}

size_t stack_peak_bytes(void) {
  const uint32_t *p = __stack_bottom;
  while (p < __stack_top && *p == STACK_PATTERN) p++;
  return (size_t)((const uint8_t *)__stack_top - (const uint8_t *)p);
}
