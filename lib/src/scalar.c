/* Fixed-point (Q16.16) transcendental functions. The float build uses libm
 * through the inline wrappers in idra/scalar.h, so this file is empty there.
 *
 * Internal formats: angles and logarithms are computed in Q30 (int64_t),
 * powers of two as an unsigned Q31 mantissa with an integer exponent, and
 * the argument reductions in Q46/Q56 so that the reduction error stays far
 * below one output LSB. Only integer arithmetic is used, and right shifts are
 * applied to non-negative values only, so results are bit-identical on every
 * platform. Constants were computed with 50-digit arithmetic (mpmath). */
#include "idra/scalar.h"

#if IDRA_SCALAR_FIXED

/* round(x / 2^shift) for signed x, ties away from zero. */
#define RSHIFT(x, s) idra_round_shift64((x), (s))

static const int64_t LOG2E_Q40 = 1586259972792LL;     /* log2(e) */
static const int64_t LN2_Q30 = 744261118LL;           /* ln(2) */
static const uint64_t SQRT2_Q32 = 6074001000ULL;      /* sqrt(2) */
static const int64_t HALF_PI_Q46 = 110534964875444LL; /* pi/2 */
static const int64_t PI_Q30 = 3373259426LL;
static const int64_t HALF_PI_Q30 = 1686629713LL;
static const int64_t PI_16_Q30 = 210828714LL;

/* ln(2)^k / k! in Q31, k = 0..11: 2^f = sum c_k f^k, truncation < 2^-33. */
static const uint64_t EXP2_POLY_Q31[12] = {
  2147483648u, 1488522236u, 515882496u, 119194166u, 20654775u, 2863360u,
  330788u, 32755u, 2838u, 219u, 15u, 1u};

/* 1/(2k+1) in Q30, k = 0..5: the odd series of atanh and atan. */
static const int64_t ODD_RECIP_Q30[6] = {
  1073741824, 357913941, 214748365, 153391689, 119304647, 97612893};

/* (-1)^k / (2k+1)! and (-1)^k / (2k)! in Q30: Taylor series on |r| <= pi/4. */
static const int64_t SIN_POLY_Q30[6] = {1073741824, -178956971, 8947849, -213044, 2959, -27};
static const int64_t COS_POLY_Q30[7] = {1073741824, -536870912, 44739243, -1491308, 26631, -296, 2};

/* tan(j pi/16), j = 0..4, and the midpoints tan((2j+1) pi/32), in Q30. */
static const int64_t TAN_J_PI_16_Q30[5] = {0, 213580528, 444758426, 717451349, 1073741824};
static const int64_t TAN_MID_Q30[4] = {105754339, 325716021, 573926962, 881197142};

idra_s idra_div(idra_s a, idra_s b) {
  if (b == 0) return a > 0 ? IDRA_S_MAX : a < 0 ? IDRA_S_MIN : 0;
  int64_t n = (a < 0 ? -(int64_t)a : a) * 65536;
  int64_t d = b < 0 ? -(int64_t)b : b;
  int64_t q = (n + d / 2) / d;
  return idra_sat64(((a < 0) != (b < 0)) ? -q : q);
}

/* round(sqrt(n)) for any n < 2^64. */
static uint64_t isqrt64_rounded(uint64_t n) {
  uint64_t r = 0, bit = (uint64_t)1 << 62;
  while (bit > n) bit >>= 2;
  while (bit) {
    if (n >= r + bit) {
      n -= r + bit;
      r = (r >> 1) + bit;
    } else {
      r >>= 1;
    }
    bit >>= 2;
  }
  /* n now holds the remainder N - r^2; round up when N > r^2 + r. */
  if (n > r) r++;
  return r;
}

idra_s idra_sqrt(idra_s a) {
  if (a <= 0) return 0;
  /* sqrt(a / 2^16) * 2^16 = sqrt(a * 2^16) */
  return (idra_s)isqrt64_rounded((uint64_t)a << 16);
}

idra_s idra_acc_sqrt(idra_acc acc) {
  if (acc <= 0) return 0;
  /* sqrt(acc / 2^32) * 2^16 = sqrt(acc) */
  return idra_sat64((int64_t)isqrt64_rounded((uint64_t)acc));
}

/* 2^y for y in Q56, split: stores floor(y) in *k and returns frac(y) in
 * Q31, rounded, in [0, 2^31]. |y| must stay below 2^61. */
static uint64_t exp2_split(int64_t y_q56, int *k) {
  const int64_t bias = (int64_t)32 << 56; /* keeps the shift operand positive */
  int64_t biased = y_q56 + bias;
  *k = (int)(biased >> 56) - 32;
  uint64_t f = (uint64_t)(biased & (((int64_t)1 << 56) - 1)); /* Q56 in [0,1) */
  return (f + ((uint64_t)1 << 24)) >> 25;                     /* Q31, rounded */
}

/* 2^f for f in Q31 [0, 1] as an unsigned Q31 mantissa in [2^31, 2^32]: the
 * degree-11 polynomial that defines every exp and tanh result. */
static uint64_t exp2_poly(uint64_t f) {
  uint64_t p = EXP2_POLY_Q31[11];
  for (int i = 10; i >= 0; i--) p = EXP2_POLY_Q31[i] + ((p * f + ((uint64_t)1 << 30)) >> 31);
  return p;
}

/* 2^y for y in Q56: the mantissa 2^frac(y) in unsigned Q31 and floor(y) in *k. */
static uint64_t exp2_parts(int64_t y_q56, int *k) { return exp2_poly(exp2_split(y_q56, k)); }

/* 2^(i/64) in Q31, i = 0..63 (from 60-digit values): idra_exp's fast path. */
static const uint32_t EXP2_64TH_Q31[64] = {
  2147483648u, 2170868212u, 2194507417u, 2218404036u, 2242560872u, 2266980759u,
  2291666561u, 2316621173u, 2341847524u, 2367348571u, 2393127307u, 2419186755u,
  2445529972u, 2472160047u, 2499080105u, 2526293303u, 2553802834u, 2581611923u,
  2609723834u, 2638141863u, 2666869345u, 2695909648u, 2725266179u, 2754942382u,
  2784941738u, 2815267765u, 2845924021u, 2876914102u, 2908241642u, 2939910317u,
  2971923842u, 3004285971u, 3037000500u, 3070071267u, 3103502151u, 3137297074u,
  3171459999u, 3205994934u, 3240905930u, 3276197082u, 3311872529u, 3347936457u,
  3384393094u, 3421246719u, 3458501653u, 3496162267u, 3534232978u, 3572718252u,
  3611622603u, 3650950594u, 3690706840u, 3730896002u, 3771522796u, 3812591987u,
  3854108391u, 3896076880u, 3938502376u, 3981389855u, 4024744348u, 4068570940u,
  4112874773u, 4157661043u, 4202935003u, 4248701965u};
static const uint64_t LN2_Q31 = 1488522236u;

/* exp2_poly(f) for f in Q31 [0, 2^31) to within a few Q31 units, in a
 * fraction of the time: 2^(i/64) from the table times 2^r for the rest
 * r < 1/64, by its cubic in t = r ln 2 < 0.011 (the t^4/24 left out is
 * below 1.3 units; measured at most 10 units from exp2_poly over a sweep of
 * every 37th f). */
static uint64_t exp2_fast(uint64_t f) {
  uint64_t t = ((f & (((uint64_t)1 << 25) - 1)) * LN2_Q31 + ((uint64_t)1 << 30)) >> 31; /* < 2^24.5 */
  uint64_t t2 = (t * t + ((uint64_t)1 << 30)) >> 31;
  uint64_t t3 = (t2 * t + ((uint64_t)1 << 30)) >> 31;
  uint64_t e = t + (t2 >> 1) + t3 / 6; /* 2^r - 1 in Q31 */
  uint64_t base = EXP2_64TH_Q31[f >> 25];
  return base + ((base * e + ((uint64_t)1 << 30)) >> 31);
}

/* idra_exp keeps the fast mantissa's rounding only when its dropped bits lie
 * at least this many Q31 units from a rounding boundary, so that the
 * polynomial (within a few units of it) rounds the same way; otherwise the
 * polynomial decides. test_scalar compares idra_exp with the polynomial
 * alone on every Q16 argument. */
#define EXP_FAST_MARGIN 64u

idra_s idra_exp(idra_s a) {
  if (a >= IDRA_C(10.5)) return IDRA_S_MAX;
  if (a <= IDRA_C(-12.0)) return 0;
  int k;
  uint64_t f = exp2_split((int64_t)a * LOG2E_Q40, &k);
  /* value = m * 2^(k-31) for the mantissa m; in Q16 that is m * 2^(k-15).
   * k >= -18 here, so the shift s stays <= 33. */
  if (k < 15 && f < ((uint64_t)1 << 31)) {
    int s = 15 - k;
    uint64_t v = exp2_fast(f) + ((uint64_t)1 << (s - 1)), low = v & (((uint64_t)1 << s) - 1);
    if (low >= EXP_FAST_MARGIN && low < ((uint64_t)1 << s) - EXP_FAST_MARGIN) return idra_sat64((int64_t)(v >> s));
  }
  uint64_t m = exp2_poly(f);
  if (k >= 15) return idra_sat64((int64_t)(m << (k - 15)));
  int s = 15 - k;
  return idra_sat64((int64_t)((m + ((uint64_t)1 << (s - 1))) >> s));
}

idra_s idra_log(idra_s a) {
  if (a <= 0) return IDRA_S_MIN;
  int msb = 30;
  while (!((uint32_t)a & ((uint32_t)1 << msb))) msb--;
  /* a = m * 2^(msb-16) with m = a / 2^msb in [1, 2), held in Q32. */
  uint64_t m = (uint64_t)(uint32_t)a << (32 - msb);
  int e = msb - 16;
  if (m > SQRT2_Q32) { /* move m into [sqrt(1/2), sqrt(2)) so |s| <= 0.172 */
    m >>= 1;
    e++;
  }
  /* ln m = 2 atanh(s), s = (m-1)/(m+1) */
  int64_t num = (int64_t)m - ((int64_t)1 << 32);
  int64_t den = (int64_t)m + ((int64_t)1 << 32);
  int64_t sn = num < 0 ? -num : num;
  int64_t s = ((sn << 30) + den / 2) / den;
  if (num < 0) s = -s;
  int64_t s2 = RSHIFT(s * s, 30);
  int64_t p = ODD_RECIP_Q30[5];
  for (int i = 4; i >= 0; i--) p = ODD_RECIP_Q30[i] + RSHIFT(p * s2, 30);
  int64_t ln_q30 = 2 * RSHIFT(s * p, 30) + (int64_t)e * LN2_Q30;
  return idra_sat64(RSHIFT(ln_q30, 14));
}

idra_s idra_tanh(idra_s a) {
  int64_t ax = a < 0 ? -(int64_t)a : a;
  /* 1 - tanh(x) < 2^-17 beyond 9 ln 2 = 6.24: the result rounds to one. */
  if (ax >= IDRA_C(6.5)) return a < 0 ? -IDRA_ONE : IDRA_ONE;
  /* tanh|x| = (1 - z) / (1 + z) with z = e^(-2|x|) in Q31. */
  int k;
  uint64_t m = exp2_parts(-2 * ax * LOG2E_Q40, &k);
  int s = -k; /* k <= 0 here */
  uint64_t z = s == 0 ? m : (m + ((uint64_t)1 << (s - 1))) >> s;
  uint64_t one = (uint64_t)1 << 31;
  if (z > one) z = one; /* x = 0 exactly */
  uint64_t num = one - z, den = one + z;
  int64_t t = (int64_t)(((num << 16) + den / 2) / den);
  return (idra_s)(a < 0 ? -t : t);
}

/* sin and cos of r in Q30, |r| <= pi/4 (+ a few LSB). */
static int64_t sin_q30(int64_t r) {
  int64_t r2 = RSHIFT(r * r, 30);
  int64_t p = SIN_POLY_Q30[5];
  for (int i = 4; i >= 0; i--) p = SIN_POLY_Q30[i] + RSHIFT(p * r2, 30);
  return RSHIFT(p * r, 30);
}
static int64_t cos_q30(int64_t r) {
  int64_t r2 = RSHIFT(r * r, 30);
  int64_t p = COS_POLY_Q30[6];
  for (int i = 5; i >= 0; i--) p = COS_POLY_Q30[i] + RSHIFT(p * r2, 30);
  return p;
}

/* sin(a + quarter * pi/2) by reduction to |r| <= pi/4. */
static idra_s sin_quadrant(idra_s a, int quarter) {
  int64_t x = (int64_t)a * ((int64_t)1 << 30); /* Q46 */
  int64_t ax = x < 0 ? -x : x;
  int64_t n = (ax + HALF_PI_Q46 / 2) / HALF_PI_Q46;
  if (x < 0) n = -n;
  int64_t r = RSHIFT(x - n * HALF_PI_Q46, 16); /* Q30 */
  int64_t v;
  switch ((n + quarter) & 3) {
  case 0: v = sin_q30(r); break;
  case 1: v = cos_q30(r); break;
  case 2: v = -sin_q30(r); break;
  default: v = -cos_q30(r); break;
  }
  return idra_sat64(RSHIFT(v, 14));
}

idra_s idra_sin(idra_s a) { return sin_quadrant(a, 0); }
idra_s idra_cos(idra_s a) { return sin_quadrant(a, 1); }

/* atan(t) for t in [0, 1] in Q30: atan t = atan c_j + atan((t - c_j)/(1 + t c_j))
 * with c_j = tan(j pi/16) nearest t, leaving |u| <= tan(pi/32) for the series. */
static int64_t atan_unit_q30(int64_t t) {
  int j = 0;
  while (j < 4 && t > TAN_MID_Q30[j]) j++;
  int64_t c = TAN_J_PI_16_Q30[j];
  int64_t num = t - c;
  int64_t den = ((int64_t)1 << 30) + RSHIFT(t * c, 30);
  int64_t an = num < 0 ? -num : num;
  int64_t u = ((an << 30) + den / 2) / den;
  if (num < 0) u = -u;
  int64_t u2 = RSHIFT(u * u, 30);
  int64_t p = ODD_RECIP_Q30[5];
  /* atan u = u (1 - u^2/3 + u^4/5 - ...): alternate the signs. */
  p = -p;
  for (int i = 4; i >= 0; i--) p = ((i & 1) ? -ODD_RECIP_Q30[i] : ODD_RECIP_Q30[i]) + RSHIFT(p * u2, 30);
  return j * PI_16_Q30 + RSHIFT(u * p, 30);
}

idra_s idra_atan2(idra_s y, idra_s x) {
  if (x == 0 && y == 0) return 0;
  int64_t ax = x < 0 ? -(int64_t)x : x, ay = y < 0 ? -(int64_t)y : y;
  int64_t angle;
  if (ay <= ax) {
    angle = atan_unit_q30(((ay << 30) + ax / 2) / ax);
  } else {
    angle = HALF_PI_Q30 - atan_unit_q30(((ax << 30) + ay / 2) / ay);
  }
  if (x < 0) angle = PI_Q30 - angle;
  if (y < 0) angle = -angle;
  return idra_sat64(RSHIFT(angle, 14));
}

#else
/* ISO C forbids an empty translation unit. */
typedef int idra_scalar_float_build_has_no_out_of_line_code;
#endif
