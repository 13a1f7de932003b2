/* The scalar type of libidra and every arithmetic helper on it.
 *
 * One source, two builds (chosen by idra/config.h, generated per variant):
 *   fixed  idra_s is Q16.16 in int32_t: 16 integer bits (sign included) and 16
 *          fraction bits. One LSB = 2^-16 = 1.526e-5. Range [-32768+2^-16,
 *          32768-2^-16]: the range is kept symmetric (IDRA_S_MIN = -IDRA_S_MAX)
 *          so that negation and abs never overflow. Every operation rounds to
 *          nearest (ties away from zero, so f(-x) = -f(x) for odd f) and
 *          saturates to that range: nothing wraps, nothing is undefined.
 *          Results are bit-identical on every platform (only 32/64-bit integer
 *          arithmetic is used, no float, no implementation-defined shifts).
 *   float  idra_s is IEEE float; the helpers are the plain operators and libm.
 *          This is the reference the fixed build is tested against.
 *
 * Module code is written once against these helpers and reads the same in
 * both builds. idra_acc is the wide accumulator for sums of products:
 * int64_t holding Q32.32 in the fixed build (exact sums of idra_s products
 * while the running sum stays within +-2^31 in real units), double otherwise.
 *
 * Error bounds of the fixed build against double-precision libm, asserted by
 * test/test_scalar.c over dense sweeps ("LSB" = 2^-16; the reference is taken
 * at the exact value of the Q16.16 argument):
 *   mul, div, recip, sqrt   correctly rounded (<= 0.5 LSB), saturating
 *   exp    x in [-11.8, 10.39]   <= 1 LSB + 2^-26 relative; 0 below, MAX above
 *   log    x > 0                 <= 1 LSB; x <= 0 gives IDRA_S_MIN
 *   tanh   any x                 <= 1 LSB
 *   sin, cos  any x              <= 1 LSB
 *   atan2  any (y, x)            <= 1 LSB; atan2(0, 0) = 0
 * Measured on x86-64 (gcc 12): every one of them reached 0.5 LSB at worst, i.e.
 * correctly rounded over the sweeps; the internal Q30/Q31 formats leave that
 * margin on purpose.
 */
#ifndef IDRA_SCALAR_H
#define IDRA_SCALAR_H

#include <stdint.h>

#include "idra/config.h"

#ifdef __cplusplus
extern "C" {
#endif

#if !defined(IDRA_SCALAR_FIXED) || (IDRA_SCALAR_FIXED != 0 && IDRA_SCALAR_FIXED != 1)
#error "idra/config.h must define IDRA_SCALAR_FIXED as 0 or 1"
#endif

#if IDRA_SCALAR_FIXED

typedef int32_t idra_s;   /* Q16.16 */
typedef int64_t idra_acc; /* Q32.32: the exact product of two idra_s */

#define IDRA_FRAC_BITS 16
#define IDRA_ONE ((idra_s)65536)
#define IDRA_HALF ((idra_s)32768)
#define IDRA_S_MAX ((idra_s)INT32_MAX)
#define IDRA_S_MIN ((idra_s)-INT32_MAX)
/* The smallest positive value (one LSB). */
#define IDRA_S_EPS ((idra_s)1)
/* A compile-time constant from a real literal, rounded to nearest. The
 * literal must lie inside the range; use idra_from_double at run time. */
#define IDRA_C(x) ((idra_s)((x) >= 0 ? (x) * 65536.0 + 0.5 : (x) * 65536.0 - 0.5))

static inline idra_s idra_sat64(int64_t v) {
  return v > INT32_MAX ? IDRA_S_MAX : v < -INT32_MAX ? IDRA_S_MIN : (idra_s)v;
}
/* v / 2^shift rounded to nearest, ties away from zero (shift in 1..62).
 * Works on the magnitude, so no intermediate can overflow. */
static inline int64_t idra_round_shift64(int64_t v, int shift) {
  uint64_t u = v >= 0 ? (uint64_t)v : -(uint64_t)v;
  uint64_t r = (u >> shift) + ((u >> (shift - 1)) & 1u);
  return v >= 0 ? (int64_t)r : -(int64_t)r;
}

static inline idra_s idra_from_int(int32_t i) { return idra_sat64((int64_t)i * 65536); }
/* Rounded to the nearest integer (ties away from zero). */
static inline int32_t idra_to_int(idra_s a) { return (int32_t)idra_round_shift64(a, 16); }
static inline idra_s idra_from_float(float f) {
  if (!(f == f)) return 0; /* NaN */
  if (f >= 32768.0f) return IDRA_S_MAX;
  if (f <= -32768.0f) return IDRA_S_MIN;
  float s = f * 65536.0f;
  return idra_sat64((int64_t)(s >= 0 ? s + 0.5f : s - 0.5f));
}
static inline float idra_to_float(idra_s a) { return (float)a * (1.0f / 65536.0f); }
static inline idra_s idra_from_double(double d) {
  if (!(d == d)) return 0;
  if (d >= 32768.0) return IDRA_S_MAX;
  if (d <= -32768.0) return IDRA_S_MIN;
  double s = d * 65536.0;
  return idra_sat64((int64_t)(s >= 0 ? s + 0.5 : s - 0.5));
}
static inline double idra_to_double(idra_s a) { return (double)a / 65536.0; }
/* Value q with frac fraction bits (0..30) converted to Q16.16, rounded. */
static inline idra_s idra_from_q(int32_t q, int frac) {
  if (frac == 16) return q;
  if (frac < 16) return idra_sat64((int64_t)q * ((int64_t)1 << (16 - frac)));
  return (idra_s)idra_round_shift64(q, frac - 16);
}

static inline idra_s idra_add(idra_s a, idra_s b) { return idra_sat64((int64_t)a + b); }
static inline idra_s idra_sub(idra_s a, idra_s b) { return idra_sat64((int64_t)a - b); }
static inline idra_s idra_neg(idra_s a) { return idra_sat64(-(int64_t)a); }
static inline idra_s idra_abs(idra_s a) { return idra_sat64(a < 0 ? -(int64_t)a : a); }
static inline idra_s idra_mul(idra_s a, idra_s b) {
  return idra_sat64(idra_round_shift64((int64_t)a * b, 16));
}
/* a * i for an integer i. */
static inline idra_s idra_mul_int(idra_s a, int32_t i) { return idra_sat64((int64_t)a * i); }
/* a / i for an integer i != 0 (i == 0 saturates like idra_div). */
static inline idra_s idra_div_int(idra_s a, int32_t i) {
  if (i == 0) return a > 0 ? IDRA_S_MAX : a < 0 ? IDRA_S_MIN : 0;
  int64_t n = a < 0 ? -(int64_t)a : a, d = i < 0 ? -(int64_t)i : i;
  int64_t q = (n + d / 2) / d;
  return idra_sat64(((a < 0) != (i < 0)) ? -q : q);
}

/* Accumulator: acc + a*b exactly; conversions round and saturate. */
static inline idra_acc idra_acc_zero(void) { return 0; }
static inline idra_acc idra_acc_mac(idra_acc acc, idra_s a, idra_s b) { return acc + (int64_t)a * b; }
static inline idra_acc idra_acc_add(idra_acc acc, idra_s a) { return acc + (int64_t)a * 65536; }
static inline idra_acc idra_acc_from(idra_s a) { return (int64_t)a * 65536; }
static inline idra_s idra_acc_to_s(idra_acc acc) { return idra_sat64(idra_round_shift64(acc, 16)); }
/* acc / n for a sample count n > 0, rounded and saturated to idra_s. */
static inline idra_s idra_acc_mean(idra_acc acc, int64_t n) {
  if (n <= 0) return 0;
  int64_t d = n * 65536;
  int64_t m = acc >= 0 ? (acc + d / 2) / d : -((-acc + d / 2) / d);
  /* Q32 / (n*2^16) -> Q16 */
  return idra_sat64(m);
}
static inline double idra_acc_to_double(idra_acc acc) { return (double)acc / 4294967296.0; }
/* acc / n for n > 0 as an accumulator, rounded (n <= 0 gives 0). */
static inline idra_acc idra_acc_div_int(idra_acc acc, int64_t n) {
  if (n <= 0) return 0;
  return acc >= 0 ? (acc + n / 2) / n : -((-acc + n / 2) / n);
}

idra_s idra_div(idra_s a, idra_s b);
idra_s idra_sqrt(idra_s a);
/* sqrt of an accumulator (a sum of squares) straight to idra_s: keeps the
 * precision of tiny sums that would round to a few LSB first. */
idra_s idra_acc_sqrt(idra_acc acc);
idra_s idra_exp(idra_s a);
idra_s idra_log(idra_s a);
idra_s idra_tanh(idra_s a);
idra_s idra_sin(idra_s a);
idra_s idra_cos(idra_s a);
idra_s idra_atan2(idra_s y, idra_s x);
/* 1/a, saturating (1/0 = IDRA_S_MAX). */
static inline idra_s idra_recip(idra_s a) { return idra_div(IDRA_ONE, a); }

#else /* float build */

#include <math.h>

typedef float idra_s;
typedef double idra_acc;

#define IDRA_FRAC_BITS 0
#define IDRA_ONE 1.0f
#define IDRA_HALF 0.5f
#define IDRA_S_MAX 3.402823466e+38f
#define IDRA_S_MIN (-3.402823466e+38f)
#define IDRA_S_EPS 1.175494351e-38f
#define IDRA_C(x) ((idra_s)(x))

static inline idra_s idra_from_int(int32_t i) { return (float)i; }
static inline int32_t idra_to_int(idra_s a) { return (int32_t)lroundf(a); }
static inline idra_s idra_from_float(float f) { return f; }
static inline float idra_to_float(idra_s a) { return a; }
static inline idra_s idra_from_double(double d) { return (float)d; }
static inline double idra_to_double(idra_s a) { return (double)a; }
static inline idra_s idra_from_q(int32_t q, int frac) { return ldexpf((float)q, -frac); }

static inline idra_s idra_add(idra_s a, idra_s b) { return a + b; }
static inline idra_s idra_sub(idra_s a, idra_s b) { return a - b; }
static inline idra_s idra_neg(idra_s a) { return -a; }
static inline idra_s idra_abs(idra_s a) { return fabsf(a); }
static inline idra_s idra_mul(idra_s a, idra_s b) { return a * b; }
static inline idra_s idra_mul_int(idra_s a, int32_t i) { return a * (float)i; }
static inline idra_s idra_div_int(idra_s a, int32_t i) { return a / (float)i; }

static inline idra_acc idra_acc_zero(void) { return 0.0; }
static inline idra_acc idra_acc_mac(idra_acc acc, idra_s a, idra_s b) { return acc + (double)a * (double)b; }
static inline idra_acc idra_acc_add(idra_acc acc, idra_s a) { return acc + (double)a; }
static inline idra_acc idra_acc_from(idra_s a) { return (double)a; }
static inline idra_s idra_acc_to_s(idra_acc acc) { return (float)acc; }
static inline idra_s idra_acc_mean(idra_acc acc, int64_t n) { return n > 0 ? (float)(acc / (double)n) : 0.0f; }
static inline double idra_acc_to_double(idra_acc acc) { return acc; }
static inline idra_acc idra_acc_div_int(idra_acc acc, int64_t n) { return n > 0 ? acc / (double)n : 0.0; }

static inline idra_s idra_div(idra_s a, idra_s b) { return a / b; }
/* __builtin_ keeps the hardware square root even under -ffreestanding. */
#if defined(__GNUC__) || defined(__clang__)
#define IDRA_SQRTF __builtin_sqrtf
#define IDRA_SQRT __builtin_sqrt
#else
#define IDRA_SQRTF sqrtf
#define IDRA_SQRT sqrt
#endif
static inline idra_s idra_sqrt(idra_s a) { return a > 0.0f ? IDRA_SQRTF(a) : 0.0f; }
static inline idra_s idra_acc_sqrt(idra_acc acc) { return acc > 0.0 ? (float)IDRA_SQRT(acc) : 0.0f; }
static inline idra_s idra_exp(idra_s a) { return expf(a); }
static inline idra_s idra_log(idra_s a) { return logf(a); }
static inline idra_s idra_tanh(idra_s a) { return tanhf(a); }
static inline idra_s idra_sin(idra_s a) { return sinf(a); }
static inline idra_s idra_cos(idra_s a) { return cosf(a); }
static inline idra_s idra_atan2(idra_s y, idra_s x) { return atan2f(y, x); }
static inline idra_s idra_recip(idra_s a) { return 1.0f / a; }

#endif

/* Helpers that read the same in both builds. */
static inline idra_s idra_min(idra_s a, idra_s b) { return a < b ? a : b; }
static inline idra_s idra_max(idra_s a, idra_s b) { return a > b ? a : b; }
static inline idra_s idra_clamp(idra_s a, idra_s lo, idra_s hi) { return a < lo ? lo : a > hi ? hi : a; }
static inline idra_s idra_sq(idra_s a) { return idra_mul(a, a); }

#define IDRA_PI IDRA_C(3.14159265358979323846)
#define IDRA_TWO_PI IDRA_C(6.28318530717958647692)

#ifdef __cplusplus
}
#endif
#endif
