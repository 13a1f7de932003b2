/* Phylogenetic Module (thesis §3.1.2): the agent's innate instincts.
 *
 * An instinct is a pure function over one filter's output returning a value
 * in [0, 1]; each instinct reads only the filter kind it is registered for
 * ("input from video sensors is processed only by instinctive functions
 * related to video input"). The module combines its instincts into the
 * phylogenetic signal (max by default), which the network broadcasts to every
 * Intentional Module; nothing flows back (§3.1).
 *
 * The instinct of both thesis experiments is saturation_fraction: "the
 * percentage of high-saturated pixels in the image" (§5.1.3), read here as
 * the share of log-polar saturation cells above a threshold (0.5) times a
 * gain (16), clipped to 1. Counting log-polar cells rather than Cartesian
 * pixels makes the fovea weigh most, so the signal reaches 1 only when a
 * coloured object is near the view centre; a whole-frame share or a gain
 * <= 8 did not work in the prototype (DESIGN.md §7). */
#ifndef IDRA_PHYLOGENETIC_H
#define IDRA_PHYLOGENETIC_H

#include <stddef.h>
#include <stdint.h>

#include "idra/filters.h"
#include "idra/scalar.h"
#include "idra/status.h"

#ifdef __cplusplus
extern "C" {
#endif

#ifndef IDRA_PHYLO_MAX_INSTINCTS
#define IDRA_PHYLO_MAX_INSTINCTS 8
#endif

/* Defaults of saturation_fraction (DESIGN.md §7). */
#define IDRA_SATURATION_DEFAULT_THRESHOLD IDRA_C(0.5)
#define IDRA_SATURATION_DEFAULT_GAIN IDRA_C(16.0)

typedef enum idra_instinct_kind {
  /* min(1, gain * share of cells > threshold) over LOGPOLAR_SATURATION only. */
  IDRA_INSTINCT_SATURATION_FRACTION = 0,
  /* The same function over the filter named in the params (any idra_s filter). */
  IDRA_INSTINCT_FRACTION_ABOVE = 1,
  /* min(1, gain * mean) over the filter named in the params (threshold unused). */
  IDRA_INSTINCT_MEAN = 2,
  IDRA_INSTINCT_KIND_COUNT
} idra_instinct_kind;

/* One registered instinct. */
typedef struct idra_instinct_params {
  idra_instinct_kind kind;
  idra_filter_kind filter; /* the only filter it reads (SATURATION_FRACTION: LOGPOLAR_SATURATION) */
  idra_s threshold;        /* cell threshold, in the filter's units */
  idra_s gain;             /* >= 0; the result is clipped to [0, 1] */
  size_t expected_len;     /* filter length it was built for; 0 = any */
} idra_instinct_params;

/* How the instincts' values make the phylogenetic signal. */
typedef enum idra_phylo_combine {
  IDRA_PHYLO_MAX = 0,     /* max_i s_i (default) */
  IDRA_PHYLO_MEAN = 1,    /* mean_i s_i */
  IDRA_PHYLO_PROBSUM = 2, /* 1 - prod_i (1 - s_i): any instinct can raise it, none lowers it */
} idra_phylo_combine;

typedef struct idra_phylogenetic_params {
  uint32_t count; /* instincts, 0..IDRA_PHYLO_MAX_INSTINCTS (0: the signal is always 0) */
  idra_instinct_params instincts[IDRA_PHYLO_MAX_INSTINCTS];
  idra_phylo_combine combine;
} idra_phylogenetic_params;

/* The module: its instincts and the values of the last step (telemetry). */
typedef struct idra_phylogenetic {
  idra_phylogenetic_params params;
  idra_s values[IDRA_PHYLO_MAX_INSTINCTS]; /* each instinct's last value, [0, 1] */
  idra_s signal;                           /* last phylogenetic signal, [0, 1] */
} idra_phylogenetic;

/* saturation_fraction with threshold 0.5 and gain 16, any length. */
idra_instinct_params idra_instinct_saturation_fraction(void);

/* The experiments' module: saturation_fraction alone, combined by max. */
idra_phylogenetic_params idra_phylogenetic_default_params(void);

/* Evaluates one instinct over its filter's output data[0..len) into *out in
 * [0, 1]. IDRA_EINVAL for bad params, NULL data or len 0; IDRA_EMISMATCH
 * if len differs from a nonzero expected_len. */
int idra_instinct_eval(const idra_instinct_params *p, const idra_s *data, size_t len, idra_s *out) IDRA_MUST_CHECK;

/* Checks and stores the instincts (kind known, filter an idra_s filter and
 * the one the kind requires, gain >= 0, combine known). */
int idra_phylogenetic_init(idra_phylogenetic *m, const idra_phylogenetic_params *params) IDRA_MUST_CHECK;

/* One step: each instinct reads views[its filter]; the combined signal goes
 * to *signal (and m->signal). On error (a needed filter missing: IDRA_EINVAL;
 * wrong length: IDRA_EMISMATCH) the signal is 0. */
int idra_phylogenetic_step(idra_phylogenetic *m, const idra_filter_view views[IDRA_FILTER_KIND_COUNT],
                           idra_s *signal) IDRA_MUST_CHECK;

#ifdef __cplusplus
}
#endif
#endif
