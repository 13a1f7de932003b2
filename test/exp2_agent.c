#include "exp2_agent.h"

#include <string.h>

static idra_im_params module_params(uint32_t input_dim, uint64_t seed) {
  idra_im_params p = idra_im_default_params(input_dim);
  p.train_samples = 2000;
  p.ica.max_components = input_dim < 32 ? input_dim : 32;
  p.ica.seed = seed;
  p.kmeans.max_clusters = 10;
  p.kmeans.threshold = IDRA_C(0.28);
  p.kmeans.min_centroid_distance = IDRA_C(0.3);
  p.kmeans.max_points = 1000;
  p.ontogenetic.learning_rate = IDRA_C(0.1);
  p.ontogenetic.fix_threshold = IDRA_C(0.8);
  p.creation_gate = IDRA_C(0.5);
  /* Appendix A.2.1: a module holding its 10 categories stops categorising.
   * Joining on after that, gated by r = max(phylogenetic, o), lets a
   * category whose weight is fixed at 1 absorb inputs that are relevant only
   * through its own learned signal: measured (fixed build, faithful, seed 0)
   * an IM3 category founded on a ball frame took 957 ball-less frames, its
   * centroid moved into them and the arm locked onto poses with the ball out
   * of view (relevant 0.96, phylogenetic 0). */
  p.when_full = IDRA_IM_FULL_STOP;
  return p;
}

void exp2_desc_make(exp2_desc *d, idra_motor_preset_id preset_id, uint64_t seed, const idra_s lo[4],
                    const idra_s hi[4]) {
  memset(d, 0, sizeof *d);
  const idra_motor_preset *preset = idra_motor_preset_get(preset_id);
  idra_agent_desc *a = &d->agent;
  a->filters = (1u << IDRA_FILTER_LOGPOLAR_GRAY) | (1u << IDRA_FILTER_LOGPOLAR_SATURATION) |
               (1u << IDRA_FILTER_JOINT_VECTOR);
  a->logpolar = idra_logpolar_default_params(160, 120);
  a->n_joints = 4;
  memcpy(a->joint_lo, lo, 4 * sizeof(idra_s));
  memcpy(a->joint_hi, hi, 4 * sizeof(idra_s));
  a->phylogenetic = idra_phylogenetic_default_params();

  const uint32_t lp = 32 * 32;
  idra_net_module_desc *im1 = &d->modules[0], *im2 = &d->modules[1], *im3 = &d->modules[2];
  im1->name = "vision";
  im1->layer = 1;
  im1->n_inputs = 1;
  im1->inputs[0] = (idra_net_input){IDRA_NET_FROM_FILTER, IDRA_FILTER_LOGPOLAR_GRAY, lp, 0};
  im1->params = module_params(lp, seed * 3 + 1);
  im2->name = "arm";
  im2->layer = 1;
  im2->n_inputs = 1;
  im2->inputs[0] = (idra_net_input){IDRA_NET_FROM_FILTER, IDRA_FILTER_JOINT_VECTOR, 4, 0};
  im2->params = module_params(4, seed * 3 + 2);
  im3->name = "world";
  im3->layer = 2;
  im3->n_inputs = 2;
  im3->inputs[0] = (idra_net_input){IDRA_NET_FROM_MODULE, 0, 10, 0};
  im3->inputs[1] = (idra_net_input){IDRA_NET_FROM_MODULE, 1, 10, 0};
  /* No signal links into IM3: a link makes IM3's phylogenetic input
   * max(phylogenetic, r1, r2), so with h = phylogenetic (faithful) IM3 learns
   * from IM1/IM2's learned signals and locks in (measured: faithful 0x random
   * in 5/5 seeds with the links, >= 2x without). IM3 still gets both
   * category vectors and the broadcast phylogenetic signal. */
  im3->n_signals = 0;
  im3->params = module_params(20, seed * 3 + 3);
  a->net.n_modules = 3;
  a->net.modules = d->modules;
  a->net.output = IDRA_NET_NONE;
  a->hebbian = preset->hebbian;

  const uint32_t state_dim = preset->state_source == IDRA_STATE_JOINTS ? 4 : 10;
  idra_motor_behavior_params b = idra_motor_dynamic_params(4, lo, hi, state_dim, preset->n_clusters, EXP2_MAX_MOVEMENTS);
  idra_motor_apply_preset(&b, preset);
  b.policy.stroke = IDRA_C(1.0);
  a->motor = idra_motor_default_params(&b, EXP2_SAMPLES, seed);
}
