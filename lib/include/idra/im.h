/* The Intentional Module (thesis §3.1.3, Fig. 3.3-3.5, Appendix A.2.1-A.2.2):
 * a Categorization Module (ICA projection + bounded online k-means) followed
 * by an Ontogenetic Module (Hebbian weights per category). It receives an
 * input vector and the phylogenetic signal, and outputs the category
 * activation vector, the relevant signal and (telemetry) the ontogenetic
 * signal.
 *
 * One step, the canonical order of DESIGN.md §2:
 *   1. w = IC (x - mean) (eq. 3.1); with IDRA_IM_NORM_L2, w <- w / |w|
 *      (DESIGN.md §7: L2-normalised projections are what made the thesis's
 *      thresholds mean "close"; a zero projection stays zero);
 *   2. y_i = activation of category i (idra_kmeans_activations, eq. 3.2);
 *   3. o = max_i y_i w_i (eq. 3.3, idra_ontogenetic_signal);
 *   4. r = max(phylogenetic, o): THIS step's relevant signal;
 *   5. if r > creation_gate: idra_kmeans_update (join the nearest category
 *      within the threshold, else found one); a founded category gets a
 *      Hebbian weight 0 (idra_ontogenetic_grow); y is recomputed. The gate
 *      covers all categorisation, as Appendix A.2.1 categorize() does. With
 *      when_full = IDRA_IM_FULL_STOP the gate also has A.2.1's other condition,
 *      `catMemory.Count < maxNumOfCluster`: once every category exists the
 *      module stops categorising (centroids no longer move);
 *   6. Hebbian update (eq. 3.4) with h = r (default) or h = phylogenetic;
 *   7. outputs y (max_categories values, 0 for unused categories), r, o.
 * o is computed before the categorisation of step 5 (it is what the goals
 * learned so far say about this input); it is not recomputed afterwards.
 *
 * Untrained module: until its ICA is trained (or loaded) a module outputs
 * y = 0, o = 0 and r = phylogenetic. In training storage it collects its
 * input vectors (idra_im_collect) up to train_samples (thesis 2,000), then
 * idra_im_train runs FastICA on them (thesis: 200 iterations, tol 1e-5, at
 * most 32 components, eigenvalue threshold 1e-4) and sets up the categories.
 * The sample storage can be given back afterwards only by re-initialising:
 * run storage (IDRA_IM_STORAGE_RUN) holds the trained model alone (what a
 * board loads from saved state, idra/persist.h).
 *
 * The k-means works on the component vector, whose length (n_components) is
 * known only after training (the ICA may keep fewer than `components`
 * directions): its storage is reserved for `components` at init and the
 * clusterer is built in it once the model exists (idra_im_activate).
 *
 * Input: one vector of input_dim values. A network (idra/net.h) builds it by
 * concatenating several sources (filters and other modules' category
 * vectors: the sensory integration of §3.1.1). */
#ifndef IDRA_IM_H
#define IDRA_IM_H

#include <stddef.h>
#include <stdint.h>

#include "idra/arena.h"
#include "idra/ica.h"
#include "idra/kmeans.h"
#include "idra/ontogenetic.h"
#include "idra/scalar.h"
#include "idra/signal.h"
#include "idra/status.h"

#ifdef __cplusplus
extern "C" {
#endif

/* How the projection is normalised before clustering (step 1). */
typedef enum idra_im_norm {
  IDRA_IM_NORM_L2 = 0,   /* w / |w|: unit vectors, Euclidean thresholds in [0, 2] (default, DESIGN.md §7) */
  IDRA_IM_NORM_NONE = 1, /* raw unit-variance components (the literal thesis reading) */
} idra_im_norm;


/* What categorisation does once all max_clusters categories exist (step 5). */
typedef enum idra_im_full {
  IDRA_IM_FULL_JOIN = 0, /* points within the threshold keep joining the nearest category (default) */
  IDRA_IM_FULL_STOP = 1, /* no more categorisation: Appendix A.2.1 categorize() gates on
                          * catMemory.Count < maxNumOfCluster. Experiment 2 uses it: joins gated by
                          * the module's own learned signal otherwise drag a category whose weight is
                          * fixed at 1 onto inputs that never had the instinct (test/exp2_agent.c). */
} idra_im_full;

/* Which storage a module is built with. */
typedef enum idra_im_storage {
  IDRA_IM_STORAGE_RUN = 0,      /* trained model only (loaded from saved state) */
  IDRA_IM_STORAGE_TRAINING = 1, /* model plus train_samples x input_dim sample storage */
  IDRA_IM_STORAGE_IN_PLACE = 2, /* run storage whose ICA rows (4 x components x input_dim bytes: 128 KiB
                                 * in experiment 1) are read in place from the saved state it was loaded
                                 * from (a board's flash): that blob must be 4-byte aligned and stay
                                 * unchanged while the module runs; little-endian targets only (the
                                 * saved byte order), IDRA_EINVAL elsewhere */
} idra_im_storage;

/* Where a module is in its life. */
typedef enum idra_im_phase {
  IDRA_IM_COLLECTING = 0, /* untrained, collecting samples (training storage) or waiting for a model (run storage) */
  IDRA_IM_READY = 1,      /* untrained, all train_samples collected: idra_im_train can run */
  IDRA_IM_TRAINED = 2,    /* ICA model present: categorising and learning */
} idra_im_phase;

/* How a module is made. Size fields of the sub-parameters are derived and
 * ignored: ica.dim = input_dim, ica.max_samples = train_samples (at least 2),
 * kmeans.dim = the trained model's n_components, ontogenetic.capacity =
 * kmeans.max_clusters. The other fields keep their meaning (ica: components,
 * iterations, tolerances, seed; kmeans: max categories, threshold, width,
 * metric; ontogenetic: learning rate and fixing threshold). */
typedef struct idra_im_params {
  uint32_t input_dim;                  /* values per input vector, 1..IDRA_ICA_MAX_DIM */
  uint32_t train_samples;              /* samples collected before training, 2..IDRA_ICA_MAX_SAMPLES (thesis 2,000) */
  idra_ica_params ica;                 /* max_components <= IDRA_KMEANS_MAX_DIM (thesis 32, 200 iter, tol 1e-5, eig 1e-4) */
  idra_kmeans_params kmeans;           /* categories: max_clusters (thesis 128), threshold, activation */
  idra_ontogenetic_params ontogenetic; /* learning rate, fixing threshold (thesis 0.1 / 0.8) */
  idra_s creation_gate;                /* categorise only when r > this, [0, 1] (thesis 0.6) */
  idra_im_norm normalise;              /* projection normalisation (default L2) */
  idra_signal_source hebbian;          /* Hebbian signal h (step 6, §3.1.3 "it could be the relevant
                                        * signal itself"): relevant (default) or phylogenetic */
  idra_im_full when_full;              /* categorisation once every category exists (default join) */
} idra_im_params;

/* A module. Caller-owned; arrays point into the arena given to init. Fields
 * are read-only for users (telemetry reads them directly). */
typedef struct idra_im {
  idra_im_params params;      /* copied at init (size fields filled in) */
  idra_im_storage storage;    /* what init reserved */
  idra_ica_model ica;         /* the projector; n_components 0 until trained */
  idra_kmeans kmeans;         /* categories; valid only when phase == IDRA_IM_TRAINED */
  idra_ontogenetic ontogenetic; /* Hebbian weights, one per category */
  idra_im_phase phase;        /* see idra_im_phase */
  uint8_t *kmeans_block;      /* storage reserved for the clusterer (internal) */
  size_t kmeans_block_bytes;  /* its size */
  idra_s *samples;            /* [train_samples * input_dim] collected inputs (training storage), else NULL */
  uint32_t collected;         /* samples stored so far, 0..train_samples */
  idra_s *projection;         /* [ica.max_components] last step's (normalised) projection; n_components used */
  idra_s *activations;        /* [kmeans.max_clusters] last step's y: 0 for unused categories, all 0 untrained */
  idra_s phylogenetic;        /* last step's phylogenetic input, [0, 1] */
  idra_s ontogenetic_signal;  /* last step's o, [0, 1] */
  idra_s relevant;            /* last step's r = max(phylogenetic, o), [0, 1] */
  int categorised;            /* 1 if the last step passed the creation gate and ran the k-means update */
  idra_kmeans_outcome outcome; /* what that update did (valid when categorised) */
  uint64_t steps;             /* idra_im_step calls since init */
} idra_im;

/* Experiment-1 settings (thesis §5.1 and DESIGN.md §7) for input_dim values:
 * 2,000 samples, 32 components, 200 iterations, tol 1e-5, eigenvalue
 * threshold 1e-4; 128 categories, Euclidean on L2-normalised projections,
 * join threshold 0.3, Gaussian width 0.5; Hebbian 0.1 / fix 0.8; creation
 * gate 0.6; h = relevant; a full module keeps joining. */
idra_im_params idra_im_default_params(uint32_t input_dim);

/* Checks every field (size fields of the sub-parameters are ignored):
 * IDRA_OK, IDRA_EINVAL or IDRA_ERANGE (sizes past the capacity limits). */
int idra_im_params_check(const idra_im_params *p) IDRA_MUST_CHECK;

/* 1 if this build accepts storage (IN_PLACE: little-endian targets only). */
int idra_im_storage_valid(idra_im_storage storage);

/* Arena bytes idra_im_init takes for p with the given storage. */
int idra_im_bytes(const idra_im_params *p, idra_im_storage storage, size_t *bytes) IDRA_MUST_CHECK;

/* Scratch bytes one idra_im_train call takes from its workspace arena (the
 * ICA trainer's, idra_ica_workspace_bytes: ~19 MB for 2,000 x 1,024 -> 32). */
int idra_im_train_workspace_bytes(const idra_im_params *p, size_t *bytes) IDRA_MUST_CHECK;

/* Checks p and takes the storage from a; the module starts untrained
 * (COLLECTING, nothing collected). IDRA_EINVAL / IDRA_ERANGE for bad params,
 * IDRA_ENOMEM for a short arena (the arena is then left as it was). */
int idra_im_init(idra_im *im, const idra_im_params *p, idra_im_storage storage, idra_arena *a) IDRA_MUST_CHECK;

/* Stores one input sample x[0..input_dim) for training. IDRA_ESTATE if the
 * module is trained, has run storage or already holds train_samples (the
 * phase then is READY); IDRA_EINVAL for NULL pointers. */
int idra_im_collect(idra_im *im, const idra_s *x) IDRA_MUST_CHECK;

/* Trains the ICA on the collected samples (scratch from ws, restored on
 * return), then sets up the categories (idra_im_activate). IDRA_ESTATE unless
 * the phase is READY; the ICA's errors (IDRA_ENOMEM for a short workspace,
 * IDRA_ERANGE for samples without variance) leave the module READY;
 * IDRA_ENOCONV installs the last estimate (the module is TRAINED and usable).
 * report may be NULL. */
int idra_im_train(idra_im *im, idra_arena *ws, idra_ica_report *report) IDRA_MUST_CHECK;

/* Once im->ica holds a model (trained, or filled by the persist loader):
 * builds the clusterer for its n_components (no categories), clears the
 * Hebbian weights and makes the module TRAINED. IDRA_ESTATE if the model is
 * empty, IDRA_EMISMATCH if it has more components than were reserved. */
int idra_im_activate(idra_im *im) IDRA_MUST_CHECK;

/* One step on input x[0..input_dim) with this step's phylogenetic signal
 * (clamped to [0, 1]): the canonical order above; results in im->activations,
 * im->ontogenetic_signal, im->relevant. An untrained module outputs zeros and
 * r = phylogenetic (it does not collect: call idra_im_collect). IDRA_EINVAL
 * for NULL pointers. Deterministic; no allocation. */
int idra_im_step(idra_im *im, const idra_s *x, idra_s phylogenetic) IDRA_MUST_CHECK;

/* Output length (the category vector's size): kmeans.max_clusters. */
uint32_t idra_im_output_len(const idra_im_params *p);

/* Categories existing now (0 when untrained). */
uint32_t idra_im_categories(const idra_im *im);

#ifdef __cplusplus
}
#endif
#endif
