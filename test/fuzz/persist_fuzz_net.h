/* The network the saved-state fuzzer loads into, shared by the harness and
 * the seed writer: two layers (IM.1 on a 64-value filter, IM.2 fed by IM.1's
 * category vector), small enough for many loads per second. */
#ifndef IDRA_FUZZ_PERSIST_NET_H
#define IDRA_FUZZ_PERSIST_NET_H

#include <string.h>

#include "idra/net.h"

enum { FZ_DIM = 64, FZ_COMPS = 8, FZ_CATS = 16, FZ_SAMPLES = 200 };

static inline idra_im_params fz_params(uint32_t dim) {
  idra_im_params p = idra_im_default_params(dim);
  p.train_samples = FZ_SAMPLES;
  p.ica.max_components = FZ_COMPS;
  p.ica.max_iter = 50;
  p.kmeans.max_clusters = FZ_CATS;
  return p;
}

static inline void fz_desc(idra_net_module_desc m[2], idra_net_desc *d) {
  memset(m, 0, 2 * sizeof m[0]);
  m[0].name = "IM.1";
  m[0].layer = 1;
  m[0].n_inputs = 1;
  m[0].inputs[0] = (idra_net_input){IDRA_NET_FROM_FILTER, IDRA_FILTER_LOGPOLAR_GRAY, FZ_DIM, 0};
  m[0].params = fz_params(FZ_DIM);
  m[1].name = "IM.2";
  m[1].layer = 2;
  m[1].n_inputs = 1;
  m[1].inputs[0] = (idra_net_input){IDRA_NET_FROM_MODULE, 0, FZ_CATS, 0};
  m[1].params = fz_params(FZ_CATS);
  memset(d, 0, sizeof *d);
  d->n_modules = 2;
  d->modules = m;
  d->filter_len[IDRA_FILTER_LOGPOLAR_GRAY] = FZ_DIM;
  d->output = IDRA_NET_NONE;
}

#endif
