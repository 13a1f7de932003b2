/* The Ontogenetic Module (thesis §3.1.3, eq. 3.3-3.4, Appendix A.2.2): one
 * Hebbian weight per category, and the ontogenetic signal that says how well
 * the current input meets the goals those weights learned.
 *
 *   signal   o = max_i (y_i w_i)                                   (eq. 3.3)
 *   learning w_i <- w_i + eta (h y_i - w_i y_i^2)                  (eq. 3.4)
 *
 * y_i is the activation of category i in [0, 1] (idra/kmeans.h), h the
 * Hebbian signal from the Intentional Module (the relevant signal by default,
 * DESIGN.md §2), eta the learning rate (thesis 0.1).
 *
 * Choices where the thesis is loose:
 *   - weights are kept in [0, 1] ("each weight is normalized between zero
 *     and one"): the update is clamped, since w* = h / y can exceed 1;
 *   - fixing: a weight that reaches fix_threshold (thesis 0.8) after an
 *     update is set to 1 in that same update and never changes again. The
 *     text says "beyond or equal"; the A.2.2 code tests '>' before the
 *     update, which fixes it one call later; we follow the text. A weight is
 *     fixed exactly when it is >= fix_threshold, so the weights alone are the
 *     state (no flags). fix_threshold > 1 disables fixing;
 *   - y and h are clamped to [0, 1];
 *   - new categories start at weight 0 (idra_ontogenetic_grow).
 * Categories are indexed like the clusters of the Categorization Module, and
 * indices never change. Fixed build: each update rounds to nearest once per
 * product (error below 2 LSB per step). */
#ifndef IDRA_ONTOGENETIC_H
#define IDRA_ONTOGENETIC_H

#include <stddef.h>
#include <stdint.h>

#include "idra/arena.h"
#include "idra/scalar.h"
#include "idra/status.h"

#ifdef __cplusplus
extern "C" {
#endif

#ifndef IDRA_ONTOGENETIC_MAX_CATEGORIES
#define IDRA_ONTOGENETIC_MAX_CATEGORIES 4096 /* weights per module */
#endif

/* How a module is made. */
typedef struct idra_ontogenetic_params {
  uint32_t capacity;    /* most categories, 1..IDRA_ONTOGENETIC_MAX_CATEGORIES (exp. 1: 128) */
  idra_s learning_rate; /* eta, in (0, 1] (thesis 0.1) */
  idra_s fix_threshold; /* > 0; a weight >= this becomes 1 for good (thesis 0.8; > 1 = never) */
} idra_ontogenetic_params;

/* A module; weights live in the arena given to init. */
typedef struct idra_ontogenetic {
  idra_ontogenetic_params params; /* copied at init */
  uint32_t count;                 /* categories in use, 0..capacity */
  idra_s *weights;                /* capacity entries in [0, 1]; entries >= count are 0 */
} idra_ontogenetic;

/* The thesis's settings (eta 0.1, fix threshold 0.8) for capacity categories. */
idra_ontogenetic_params idra_ontogenetic_default_params(uint32_t capacity);

/* Arena bytes idra_ontogenetic_init needs (0 for invalid params). */
size_t idra_ontogenetic_bytes(const idra_ontogenetic_params *params);

/* Checks params, takes the weights from the arena; no categories yet.
 * IDRA_EINVAL for bad params or NULL pointers, IDRA_ENOMEM for a short arena. */
int idra_ontogenetic_init(idra_ontogenetic *o, const idra_ontogenetic_params *params, idra_arena *arena)
    IDRA_MUST_CHECK;

/* Extends the module to count categories; the new ones get weight 0.
 * count < current count is IDRA_EINVAL (categories are never removed),
 * count > capacity IDRA_ERANGE; nothing changes on error. */
int idra_ontogenetic_grow(idra_ontogenetic *o, uint32_t count) IDRA_MUST_CHECK;

/* Eq. 3.3: max over the count categories of y[i] * w[i] (0 with none). */
idra_s idra_ontogenetic_signal(const idra_ontogenetic *o, const idra_s *y);

/* Eq. 3.4 for every category i < count with activation y[i] and Hebbian
 * signal h, then the fixing rule. */
void idra_ontogenetic_learn(idra_ontogenetic *o, const idra_s *y, idra_s h);

/* 1 if category i's weight is fixed at 1. */
int idra_ontogenetic_is_fixed(const idra_ontogenetic *o, uint32_t i);

/* Loads saved weights (count of them). IDRA_ECORRUPT (module unchanged) if
 * count > capacity or a weight is outside [0, 1] or is >= fix_threshold
 * without being 1; IDRA_EINVAL for NULL pointers. */
int idra_ontogenetic_restore(idra_ontogenetic *o, uint32_t count, const idra_s *weights) IDRA_MUST_CHECK;

#ifdef __cplusplus
}
#endif
#endif
