/* One seed of the synthetic experiment 1 (thesis §5.1, DESIGN.md §6) on
 * the toy world of test/toyworld_exp1, run through the real core: the
 * filters, the saturation instinct on logpolar_saturation, a one-module
 * network on the feed's filter, and the random gaze walk of eq. 5.1 in
 * nao_sim.ini's gaze box driven by the module's relevant signal (each
 * step's relevant signal sets the next gaze move).
 *
 * A seed: the ICA is trained on EXP1_TRAIN_VIEWS views of board A at
 * uniformly random gazes (collected by the network in training storage),
 * then three phases of EXP1_PHASE_STEPS steps on boards A, B, A, from the
 * network as saved after training (exp1_training: one training can serve
 * several scenes that share board A; save and load keep every bit). The
 * metrics come from tools/common/exp1_metrics (the code idra-report uses
 * for simulator logs), "the star" being the target kind; R2's denominator
 * is an EXP1_BASELINE_STEPS walk with relevant = 0 on board A, geometry
 * only, and R4 counts board A's shapes of other kinds.
 *
 * Shared by test_experiment1_synthetic (the thesis's scene) and
 * test_experiment1_variants (the variant scenes); compiled into each test
 * for its scalar build. */
#ifndef IDRA_TEST_EXP1_RIG_H
#define IDRA_TEST_EXP1_RIG_H

#include <stdint.h>

#include "exp1_metrics.h"
#include "idra/filters.h"
#include "idra/im.h"
#include "toyworld_exp1.h"

enum { EXP1_PHASE_STEPS = 1000, EXP1_TRAIN_VIEWS = 2000, EXP1_BASELINE_STEPS = 100000 };

/* What the Intentional Module sees and how it learns. */
typedef struct exp1_feed {
  idra_filter_kind filter;         /* IDRA_FILTER_LOGPOLAR_GRAY or IDRA_FILTER_LOGPOLAR_SPECTRUM */
  idra_lpspectrum_params spectrum; /* the spectrum filter (built either way: the net is told its length) */
  idra_im_params im;               /* the module; the rig sets input_dim (the filter's length),
                                    * train_samples (EXP1_TRAIN_VIEWS) and ica.seed (seed + 1) */
  idra_s return_gain;              /* the net's [behavior gaze] return_gain (0: the thesis walk) */
  uint32_t return_after;           /* and its return_after */
} exp1_feed;

/* What one seed gave. */
typedef struct exp1_seed_result {
  exp1_metrics m;           /* R1-R3, and R4 */
  double max_phylogenetic_a; /* largest phylogenetic signal on board A (phases 1 and 3) */
} exp1_seed_result;

/* The network of one seed right after its ICA training on a board A, saved
 * (idra_net_save_blob): what the phases start from. It depends only on the
 * feed, the seed and board A, so variants that share board A share it. */
typedef struct exp1_training {
  uint8_t *blob;
  size_t len;
} exp1_training;

/* Trains the network of this seed on board a. Every function here fails the
 * calling test (CMocka) if the core reports an error. */
exp1_training exp1_train(const exp1_feed *feed, uint64_t seed, const toy_world *a);
void exp1_training_free(exp1_training *t);

/* Runs the three phases of one seed from its training (made with the same
 * feed, seed and board a) on boards a (phases 1 and 3) and b (phase 2)
 * with target as the star, and computes the metrics. */
exp1_seed_result exp1_run_phases(const exp1_feed *feed, uint64_t seed, const exp1_training *trained,
                                 const toy_world *a, const toy_world *b, sim_shape_kind target);

/* exp1_train, then exp1_run_phases. */
exp1_seed_result exp1_run_seed(const exp1_feed *feed, uint64_t seed, const toy_world *a, const toy_world *b,
                               sim_shape_kind target);

#endif
