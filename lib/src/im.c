#include "idra/im.h"

#include <string.h>

#include "idra/vec.h"

idra_im_params idra_im_default_params(uint32_t input_dim) {
  idra_im_params p;
  memset(&p, 0, sizeof p);
  p.input_dim = input_dim;
  p.train_samples = 2000;
  idra_ica_params_default(&p.ica, input_dim, p.train_samples);
  p.kmeans = idra_kmeans_default_params(p.ica.max_components, 128);
  p.ontogenetic = idra_ontogenetic_default_params(128);
  p.creation_gate = IDRA_C(0.6);
  p.normalise = IDRA_IM_NORM_L2;
  p.hebbian = IDRA_SIGNAL_RELEVANT;
  p.when_full = IDRA_IM_FULL_JOIN;
  return p;
}

/* The parameters with every derived size field filled in. */
static idra_im_params derived(const idra_im_params *p) {
  idra_im_params d = *p;
  d.ica.dim = d.input_dim;
  d.ica.max_samples = d.train_samples;
  d.kmeans.dim = d.ica.max_components;
  d.ontogenetic.capacity = d.kmeans.max_clusters;
  return d;
}

int idra_im_params_check(const idra_im_params *p) {
  if (!p) return IDRA_EINVAL;
  idra_im_params d = derived(p);
  if (d.input_dim == 0 || d.train_samples < 2) return IDRA_EINVAL;
  int rc = idra_ica_params_check(&d.ica);
  if (rc != IDRA_OK) return rc;
  if (d.ica.max_components > IDRA_KMEANS_MAX_DIM) return IDRA_ERANGE;
  if (idra_kmeans_bytes(&d.kmeans) == 0 || idra_ontogenetic_bytes(&d.ontogenetic) == 0) return IDRA_EINVAL;
  if (!(d.creation_gate >= 0 && d.creation_gate <= IDRA_ONE)) return IDRA_EINVAL;
  if (d.normalise != IDRA_IM_NORM_L2 && d.normalise != IDRA_IM_NORM_NONE) return IDRA_EINVAL;
  if (d.hebbian != IDRA_SIGNAL_RELEVANT && d.hebbian != IDRA_SIGNAL_PHYLOGENETIC) return IDRA_EINVAL;
  if (d.when_full != IDRA_IM_FULL_JOIN && d.when_full != IDRA_IM_FULL_STOP) return IDRA_EINVAL;
  return IDRA_OK;
}

int idra_im_storage_valid(idra_im_storage storage) {
#if defined(__BYTE_ORDER__) && __BYTE_ORDER__ == __ORDER_LITTLE_ENDIAN__
  if (storage == IDRA_IM_STORAGE_IN_PLACE) return 1;
#endif
  return storage == IDRA_IM_STORAGE_RUN || storage == IDRA_IM_STORAGE_TRAINING;
}

int idra_im_bytes(const idra_im_params *p, idra_im_storage storage, size_t *bytes) {
  if (!bytes) return IDRA_EINVAL;
  int rc = idra_im_params_check(p);
  if (rc != IDRA_OK) return rc;
  if (!idra_im_storage_valid(storage)) return IDRA_EINVAL;
  idra_im_params d = derived(p);
  size_t total = 0, part = 0;
  if ((rc = idra_ica_model_bytes_in_place(&d.ica, storage == IDRA_IM_STORAGE_IN_PLACE, &part)) != IDRA_OK) return rc;
  if ((rc = idra_arena_size_add(&total, part, 0)) != IDRA_OK) return rc;
  if ((rc = idra_arena_size_add(&total, idra_kmeans_bytes(&d.kmeans), 0)) != IDRA_OK) return rc;
  if ((rc = idra_arena_size_add(&total, idra_ontogenetic_bytes(&d.ontogenetic), 0)) != IDRA_OK) return rc;
  if ((rc = idra_arena_size_add(&total, (size_t)d.ica.max_components * sizeof(idra_s), 0)) != IDRA_OK) return rc;
  if ((rc = idra_arena_size_add(&total, (size_t)d.kmeans.max_clusters * sizeof(idra_s), 0)) != IDRA_OK) return rc;
  if (storage == IDRA_IM_STORAGE_TRAINING) {
    if ((rc = idra_size_mul(&part, d.train_samples, d.input_dim)) != IDRA_OK) return rc;
    if ((rc = idra_size_mul(&part, part, sizeof(idra_s))) != IDRA_OK) return rc;
    if ((rc = idra_arena_size_add(&total, part, 0)) != IDRA_OK) return rc;
  }
  *bytes = total;
  return IDRA_OK;
}

int idra_im_train_workspace_bytes(const idra_im_params *p, size_t *bytes) {
  if (!bytes) return IDRA_EINVAL;
  int rc = idra_im_params_check(p);
  if (rc != IDRA_OK) return rc;
  idra_im_params d = derived(p);
  return idra_ica_workspace_bytes(&d.ica, bytes);
}

int idra_im_init(idra_im *im, const idra_im_params *p, idra_im_storage storage, idra_arena *a) {
  if (!im || !a) return IDRA_EINVAL;
  size_t need = 0;
  int rc = idra_im_bytes(p, storage, &need);
  if (rc != IDRA_OK) return rc;
  idra_im_params d = derived(p);
  idra_arena_mark_t mark = idra_arena_mark(a);
  memset(im, 0, sizeof *im);
  im->params = d;
  im->storage = storage;
  im->phase = IDRA_IM_COLLECTING;
  rc = idra_ica_model_init_in_place(&im->ica, &d.ica, storage == IDRA_IM_STORAGE_IN_PLACE, a);
  if (rc == IDRA_OK) rc = idra_ontogenetic_init(&im->ontogenetic, &d.ontogenetic, a);
  if (rc == IDRA_OK) {
    im->kmeans_block_bytes = idra_kmeans_bytes(&d.kmeans);
    im->kmeans_block = idra_arena_alloc(a, im->kmeans_block_bytes, 0);
    im->projection = idra_arena_zalloc(a, (size_t)d.ica.max_components * sizeof(idra_s), 0);
    im->activations = idra_arena_zalloc(a, (size_t)d.kmeans.max_clusters * sizeof(idra_s), 0);
    if (!im->kmeans_block || !im->projection || !im->activations) rc = IDRA_ENOMEM;
  }
  if (rc == IDRA_OK && storage == IDRA_IM_STORAGE_TRAINING) {
    im->samples = idra_arena_alloc(a, (size_t)d.train_samples * d.input_dim * sizeof(idra_s), 0);
    if (!im->samples) rc = IDRA_ENOMEM;
  }
  if (rc != IDRA_OK) {
    idra_arena_reset(a, mark);
    memset(im, 0, sizeof *im);
    return rc;
  }
  return IDRA_OK;
}

int idra_im_collect(idra_im *im, const idra_s *x) {
  if (!im || !x) return IDRA_EINVAL;
  if (im->phase != IDRA_IM_COLLECTING || !im->samples) return IDRA_ESTATE;
  memcpy(im->samples + (size_t)im->collected * im->params.input_dim, x, im->params.input_dim * sizeof(idra_s));
  if (++im->collected == im->params.train_samples) im->phase = IDRA_IM_READY;
  return IDRA_OK;
}

int idra_im_activate(idra_im *im) {
  if (!im) return IDRA_EINVAL;
  uint32_t k = im->ica.n_components;
  if (k == 0) return IDRA_ESTATE;
  if (k > im->params.ica.max_components) return IDRA_EMISMATCH;
  idra_kmeans_params kp = im->params.kmeans;
  kp.dim = k;
  idra_arena a;
  int rc = idra_arena_init(&a, im->kmeans_block, im->kmeans_block_bytes);
  if (rc == IDRA_OK) rc = idra_kmeans_init(&im->kmeans, &kp, &a);
  if (rc != IDRA_OK) return rc;
  memset(im->ontogenetic.weights, 0, im->ontogenetic.params.capacity * sizeof(idra_s));
  im->ontogenetic.count = 0;
  memset(im->activations, 0, im->params.kmeans.max_clusters * sizeof(idra_s));
  im->phase = IDRA_IM_TRAINED;
  return IDRA_OK;
}

int idra_im_train(idra_im *im, idra_arena *ws, idra_ica_report *report) {
  if (!im || !ws) return IDRA_EINVAL;
  if (im->phase != IDRA_IM_READY) return IDRA_ESTATE;
  int rc = idra_ica_train(&im->ica, &im->params.ica, im->samples, im->collected, ws, report);
  if (rc != IDRA_OK && rc != IDRA_ENOCONV) return rc;
  int rc2 = idra_im_activate(im);
  return rc2 != IDRA_OK ? rc2 : rc;
}

uint32_t idra_im_output_len(const idra_im_params *p) { return p ? p->kmeans.max_clusters : 0; }

uint32_t idra_im_categories(const idra_im *im) { return im && im->phase == IDRA_IM_TRAINED ? im->kmeans.count : 0; }

int idra_im_step(idra_im *im, const idra_s *x, idra_s phylogenetic) {
  if (!im || !x) return IDRA_EINVAL;
#if !IDRA_SCALAR_FIXED
  if (!(phylogenetic == phylogenetic)) phylogenetic = 0;
#endif
  phylogenetic = idra_clamp(phylogenetic, 0, IDRA_ONE);
  im->phylogenetic = phylogenetic;
  im->categorised = 0;
  im->steps++;
  if (im->phase != IDRA_IM_TRAINED) {
    im->ontogenetic_signal = 0;
    im->relevant = phylogenetic;
    return IDRA_OK;
  }
  const uint32_t k = im->ica.n_components;
  idra_s *w = im->projection;
  int rc = idra_ica_project(&im->ica, x, w); /* 1. eq. 3.1 */
  if (rc != IDRA_OK) return rc;
  if (im->params.normalise == IDRA_IM_NORM_L2) (void)idra_vec_normalize(w, w, k); /* a zero vector stays zero */
  idra_s *y = im->activations;
  idra_kmeans_activations(&im->kmeans, w, y);                /* 2. eq. 3.2 */
  idra_s o = idra_ontogenetic_signal(&im->ontogenetic, y);   /* 3. eq. 3.3 */
  idra_s r = idra_max(phylogenetic, o);                      /* 4. */
  const int full = im->params.when_full == IDRA_IM_FULL_STOP && im->kmeans.count >= im->kmeans.params.max_clusters;
  if (r > im->params.creation_gate && !full) {               /* 5. A.2.1 categorize() */
    rc = idra_kmeans_update(&im->kmeans, w, NULL, &im->outcome);
    if (rc != IDRA_OK) return rc;
    im->categorised = 1;
    if (im->outcome == IDRA_KMEANS_FOUNDED) {
      rc = idra_ontogenetic_grow(&im->ontogenetic, im->kmeans.count);
      if (rc != IDRA_OK) return rc;
    }
    if (im->outcome == IDRA_KMEANS_FOUNDED || im->outcome == IDRA_KMEANS_JOINED)
      idra_kmeans_activations(&im->kmeans, w, y);
  }
  idra_s h = im->params.hebbian == IDRA_SIGNAL_PHYLOGENETIC ? phylogenetic : r;
  idra_ontogenetic_learn(&im->ontogenetic, y, h);            /* 6. eq. 3.4 */
  im->ontogenetic_signal = o;                                /* 7. */
  im->relevant = r;
  return IDRA_OK;
}
