/* Motor primitives (thesis §3.2.1): elementary muscle activations over a
 * normalised time axis 0..100, combined linearly into movements (eq. 3.6).
 *
 * A bank holds P primitives sampled at S points t_k = 100 (k + 0.5) / S (the
 * midpoints of S equal sub-steps, which is how a movement is executed, see
 * idra/profile.h). Centres are spread evenly, c_i = 100 (i + 0.5) / P
 * (P = 5: 10, 30, 50, 70, 90).
 *   Gaussian (eq. 3.5): p_i(t) = exp(-(t - c_i)^2 / (2 sigma^2)); thesis sigma 6.7.
 *   Cosine (Appendix D names it without a formula; our choice): a raised-cosine
 *     bump p_i(t) = (1 + cos(pi (t - c_i) / h)) / 2 for |t - c_i| < h, else 0,
 *     with h = 100 / P, the centre spacing, so neighbouring bumps overlap by
 *     half and the bank sums to one between the first and last centre.
 * The table is computed once at init; synthesis is a P x S product. */
#ifndef IDRA_PRIMITIVES_H
#define IDRA_PRIMITIVES_H

#include <stddef.h>
#include <stdint.h>

#include "idra/arena.h"
#include "idra/scalar.h"
#include "idra/status.h"

#ifdef __cplusplus
extern "C" {
#endif

#ifndef IDRA_PRIMITIVES_MAX_COUNT
#define IDRA_PRIMITIVES_MAX_COUNT 64 /* primitives per bank */
#endif
#ifndef IDRA_PRIMITIVES_MAX_SAMPLES
#define IDRA_PRIMITIVES_MAX_SAMPLES 1024 /* time samples per movement */
#endif

/* Samples S of a movement's activation profile when a caller has no reason to choose (20: a 1 s movement at 20 Hz). */
#ifndef IDRA_PRIMITIVES_DEFAULT_SAMPLES
#define IDRA_PRIMITIVES_DEFAULT_SAMPLES 20
#endif

/* The time axis of a movement: primitives live on 0..100. */
#define IDRA_PRIMITIVES_T_END IDRA_C(100.0)

typedef enum idra_primitive_shape {
  IDRA_PRIMITIVE_GAUSSIAN = 0, /* eq. 3.5 */
  IDRA_PRIMITIVE_COSINE = 1,   /* raised cosine, half-width = centre spacing */
} idra_primitive_shape;

/* How a bank is made. */
typedef struct idra_primitives_params {
  idra_primitive_shape shape;
  uint32_t count;   /* P, 1..IDRA_PRIMITIVES_MAX_COUNT (thesis: 5) */
  uint32_t samples; /* S, 1..IDRA_PRIMITIVES_MAX_SAMPLES */
  idra_s sigma;     /* Gaussian width in time units (thesis 6.7), > 0; unused by cosine */
} idra_primitives_params;

/* A bank: table[i * samples + k] = p_i(t_k). The table lives in the arena
 * given to init; the struct only points at it. */
typedef struct idra_primitives {
  idra_primitives_params params;
  idra_s *table; /* count x samples, row-major, in [0, 1] */
} idra_primitives;

/* The thesis's experiment-2 bank: 5 Gaussians, sigma 6.7, over S samples. */
idra_primitives_params idra_primitives_default_params(uint32_t samples);

/* Arena bytes idra_primitives_init needs (0 for invalid params). */
size_t idra_primitives_bytes(const idra_primitives_params *params);

/* Checks params, allocates and fills the table. */
int idra_primitives_init(idra_primitives *bank, const idra_primitives_params *params,
                         idra_arena *arena) IDRA_MUST_CHECK;

/* Centre of primitive i (time units). */
idra_s idra_primitives_centre(const idra_primitives_params *params, uint32_t i);

/* Time of sample k (time units). */
idra_s idra_primitives_time(const idra_primitives_params *params, uint32_t k);

/* p_i(t) evaluated directly (the table holds the same values). */
idra_s idra_primitive_value(const idra_primitives_params *params, uint32_t i, idra_s t);

/* Eq. 3.6: out[k] = sum_i weights[i] p_i(t_k), k < samples. */
void idra_primitives_synthesize(const idra_primitives *bank, const idra_s *weights, idra_s *out);

#ifdef __cplusplus
}
#endif
#endif
