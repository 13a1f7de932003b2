#include "idra/rng.h"

void idra_rng_seed(idra_rng *r, uint64_t seed, uint64_t stream) {
  r->state = 0;
  r->inc = (stream << 1) | 1u;
  (void)idra_rng_u32(r);
  r->state += seed;
  (void)idra_rng_u32(r);
}

uint32_t idra_rng_u32(idra_rng *r) {
  uint64_t old = r->state;
  r->state = old * 6364136223846793005ULL + r->inc;
  uint32_t xorshifted = (uint32_t)(((old >> 18) ^ old) >> 27);
  uint32_t rot = (uint32_t)(old >> 59);
  return (xorshifted >> rot) | (xorshifted << ((32u - rot) & 31u));
}

uint32_t idra_rng_below(idra_rng *r, uint32_t n) {
  if (n == 0) return 0;
  uint64_t m = (uint64_t)idra_rng_u32(r) * n;
  uint32_t low = (uint32_t)m;
  if (low < n) {
    uint32_t threshold = (uint32_t)(-n) % n;
    while (low < threshold) {
      m = (uint64_t)idra_rng_u32(r) * n;
      low = (uint32_t)m;
    }
  }
  return (uint32_t)(m >> 32);
}

idra_s idra_rng_uniform01(idra_rng *r) {
#if IDRA_SCALAR_FIXED
  return (idra_s)(idra_rng_u32(r) >> 16);
#else
  return (float)(idra_rng_u32(r) >> 8) * (1.0f / 16777216.0f);
#endif
}

idra_s idra_rng_uniform(idra_rng *r, idra_s lo, idra_s hi) {
  return idra_add(lo, idra_mul(idra_sub(hi, lo), idra_rng_uniform01(r)));
}

idra_s idra_rng_gauss(idra_rng *r) {
  /* u1 in (0, 1] so the logarithm is finite. */
  idra_s u1 = idra_sub(IDRA_ONE, idra_rng_uniform01(r));
  idra_s u2 = idra_rng_uniform01(r);
  idra_s radius = idra_sqrt(idra_mul_int(idra_neg(idra_log(u1)), 2));
  return idra_mul(radius, idra_cos(idra_mul(IDRA_TWO_PI, u2)));
}
