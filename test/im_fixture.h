/* Small Intentional Modules for the im, net and persist suites: clustered
 * synthetic inputs (a few prototypes plus noise) that an ICA can train on
 * and a k-means can categorise, and module descriptions around them. */
#ifndef IDRA_TEST_IM_FIXTURE_H
#define IDRA_TEST_IM_FIXTURE_H

#include "test_util.h"

#include "idra/im.h"
#include "idra/net.h"
#include "idra/rng.h"

enum { FX_PROTOS = 4, FX_MAX_DIM = 1024 };

/* Prototypes of a dim-value input (deterministic). */
typedef struct fx_source {
  uint32_t dim;
  idra_rng rng;
  double proto[FX_PROTOS][FX_MAX_DIM];
} fx_source;

static inline void fx_source_init(fx_source *s, uint32_t dim, uint64_t seed) {
  s->dim = dim;
  idra_rng_seed(&s->rng, seed, 3);
  for (int p = 0; p < FX_PROTOS; p++)
    for (uint32_t j = 0; j < dim; j++) s->proto[p][j] = D(idra_rng_uniform01(&s->rng));
}

/* One input near prototype p (p < 0: a random one), noise sd 0.05. */
static inline int fx_sample(fx_source *s, int p, idra_s *x) {
  if (p < 0) p = (int)idra_rng_below(&s->rng, FX_PROTOS);
  for (uint32_t j = 0; j < s->dim; j++) x[j] = S(s->proto[p][j] + 0.05 * D(idra_rng_gauss(&s->rng)));
  return p;
}

/* Module parameters for a small test: dim inputs, comps components, cats categories, n samples. */
static inline idra_im_params fx_params(uint32_t dim, uint32_t comps, uint32_t cats, uint32_t n) {
  idra_im_params p = idra_im_default_params(dim);
  p.train_samples = n;
  p.ica.max_components = comps;
  p.ica.max_iter = 100;
  p.ica.tol = IDRA_ICA_FRAC(1e-4);
  p.kmeans.max_clusters = cats;
  return p;
}

/* A module description reading one filter (IDRA_FILTER_LOGPOLAR_GRAY unless told). */
static inline idra_net_module_desc fx_filter_module(const char *name, uint32_t layer, uint32_t filter, idra_im_params p) {
  idra_net_module_desc m;
  memset(&m, 0, sizeof m);
  m.name = name;
  m.layer = layer;
  m.n_inputs = 1;
  m.inputs[0] = (idra_net_input){IDRA_NET_FROM_FILTER, filter, p.input_dim, 0};
  m.params = p;
  return m;
}

#endif
