/* Shared helpers of the CMocka suites: every suite builds once per scalar
 * variant, and tolerances are stated per build. */
#ifndef IDRA_TEST_UTIL_H
#define IDRA_TEST_UTIL_H

#include <math.h>
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <stdio.h>
#include <string.h>

#include <cmocka.h>

#include "idra/scalar.h"

#ifndef M_PI
#define M_PI 3.14159265358979323846
#endif

/* One LSB of the fixed build, as a real number. */
#define FIXED_LSB (1.0 / 65536.0)

/* Picks the tolerance of the build under test. */
#if IDRA_SCALAR_FIXED
#define PER_BUILD(fixed_value, float_value) (fixed_value)
#else
#define PER_BUILD(fixed_value, float_value) (float_value)
#endif

#define S(x) idra_from_double(x)
#define D(x) idra_to_double(x)

/* Fails the test, naming what and where, when |got - want| > tol. */
#define assert_close(got, want, tol)                                              \
  do {                                                                            \
    double got_ = (got), want_ = (want), tol_ = (tol);                            \
    if (!(fabs(got_ - want_) <= tol_))                                            \
      fail_msg("%s = %.9g, expected %.9g within %.3g", #got, got_, want_, tol_);  \
  } while (0)

/* FNV-1a over 32-bit words: pins fixed-point results in checksums. */
static inline uint32_t fnv1a_u32(uint32_t h, uint32_t v) {
  for (int i = 0; i < 4; i++) {
    h ^= (v >> (8 * i)) & 0xffu;
    h *= 16777619u;
  }
  return h;
}
#define FNV_INIT 2166136261u

#endif
