/* The stack's high-water mark by painting: reset fills the stack reserve
 * (below its own frame) with a pattern, and the deepest word no longer
 * holding it marks how far the stack has grown since. A function whose
 * frame skips words without writing them could hide below the mark by
 * at most that frame's unwritten words. */
#ifndef IDRA_BOARD_STACK_PAINT_H
#define IDRA_BOARD_STACK_PAINT_H

#include <stddef.h>

/* Paints the reserve from its bottom to just below the caller's frame (done by reset). */
void stack_paint(void);

/* Bytes of stack used since stack_paint, at most the reserve's size. */
size_t stack_peak_bytes(void);

#endif
