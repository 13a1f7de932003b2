/* A small seeded random generator (PCG32, O'Neill 2014) in a caller struct.
 *
 * The core never calls rand(): every random choice draws from an idra_rng the
 * caller owns, so the same seed gives the same stream on every platform and in
 * both scalar builds (the integer stream is identical; the fixed build's
 * idra_s draws are bit-identical across platforms). */
#ifndef IDRA_RNG_H
#define IDRA_RNG_H

#include <stdint.h>

#include "idra/scalar.h"

#ifdef __cplusplus
extern "C" {
#endif

/* Generator state: 64-bit LCG state plus an odd stream increment. */
typedef struct idra_rng {
  uint64_t state;
  uint64_t inc;
} idra_rng;

/* Seeds the generator; stream selects one of 2^63 independent sequences. */
void idra_rng_seed(idra_rng *r, uint64_t seed, uint64_t stream);

/* Next 32 uniformly distributed bits. */
uint32_t idra_rng_u32(idra_rng *r);

/* Uniform integer in [0, n) without modulo bias (Lemire's method); 0 if n == 0. */
uint32_t idra_rng_below(idra_rng *r, uint32_t n);

/* Uniform in [0, 1): fixed build 2^-16 resolution, float build 2^-24. */
idra_s idra_rng_uniform01(idra_rng *r);

/* Uniform in [lo, hi) (saturating in the fixed build). */
idra_s idra_rng_uniform(idra_rng *r, idra_s lo, idra_s hi);

/* Standard normal draw (Box-Muller, one value per call). The fixed build
 * clips to about +-4.7 sigma (from the 2^-16 resolution of the uniform). */
idra_s idra_rng_gauss(idra_rng *r);

#ifdef __cplusplus
}
#endif
#endif
