/* Integer division rounded to nearest, for the library's integer kernels
 * (both scalar builds use it: the results are integers either way). */
#ifndef IDRA_SRC_DIV_ROUND_H
#define IDRA_SRC_DIV_ROUND_H

#include <stdint.h>

/* a / b rounded to nearest (ties away from zero), b != 0. On magnitudes, so
 * no intermediate overflows. */
static inline int64_t idra_div_round64(int64_t a, int64_t b) {
  uint64_t ua = a < 0 ? -(uint64_t)a : (uint64_t)a, ub = b < 0 ? -(uint64_t)b : (uint64_t)b;
  uint64_t q = (ua + ub / 2) / ub;
  return ((a < 0) != (b < 0)) ? -(int64_t)q : (int64_t)q;
}

#endif
