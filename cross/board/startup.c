/* Cortex-M4 reset: the vector table, C runtime set-up (the stack painted
 * for stack_paint.h, .data copied from flash, .bss and .ccm zeroed, FPU
 * enabled: the library's float build and the hard-float ABI need it), then
 * main(argc, argv) with the semihosting command line (C has no constructors
 * to run), and its return value as QEMU's exit status. */
#include <stdint.h>
#include <stdlib.h>

#include "icount.h"
#include "semihost.h"
#include "stack_paint.h"

extern uint32_t __data_load[], __data_start[], __data_end[], __bss_start[], __bss_end[], __ccm_start[], __ccm_end[],
    __stack_top[];
int main(int argc, char **argv);
void Reset_Handler(void);
void Fault_Handler(void);

void Reset_Handler(void) {
  stack_paint();
  for (uint32_t *s = __data_load, *d = __data_start; d < __data_end;) *d++ = *s++;
  for (uint32_t *d = __bss_start; d < __bss_end;) *d++ = 0;
  for (uint32_t *d = __ccm_start; d < __ccm_end;) *d++ = 0;
  volatile uint32_t *cpacr = (volatile uint32_t *)0xE000ED88u;
  *cpacr |= 0xFu << 20; /* CP10, CP11: full access */
  __asm__ volatile("dsb\n\tisb" ::: "memory");
  icount_start();
  static char *argv[16];
  int argc = semihost_args(argv, 16);
  exit(main(argc, argv));
}

/* Any fault ends the run with a status no test returns. */
void Fault_Handler(void) { semihost_exit(99); }

/* Initial stack pointer, then the handlers (ARMv7-M ARM B1.5.3). */
typedef struct vector_table {
  void *stack_top;
  void (*handler[15])(void);
} vector_table;
__attribute__((section(".isr_vector"), used)) static const vector_table vectors = {
    __stack_top,
    {Reset_Handler, Fault_Handler, Fault_Handler, Fault_Handler, Fault_Handler, Fault_Handler, 0, 0, 0, 0,
     Fault_Handler, Fault_Handler, 0, Fault_Handler, SysTick_Handler},
};
