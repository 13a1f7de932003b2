/* The experiment-2 agent of thesis §5.2.2-5.2.3 as an idra_agent_desc
 * (test and benchmark helper): IM1 on log-polar gray (1,024), IM2 on the 4
 * right-arm joints, IM3 in layer 2 fed by both category vectors (no signal
 * links: see exp2_agent.c); the saturation instinct; one dynamic behavior on the 4 arm
 * joints with 5 Gaussian primitives (sigma 6.7) over EXP2_SAMPLES samples,
 * stroke 1 rad; thesis thresholds: creation gate 0.5, k-means threshold
 * 0.28, minimum centroid distance 0.3, 1,000 points per cluster, 10
 * categories, Hebbian 0.1 / fix 0.8, best-movement threshold 0.8; ICA 2,000
 * samples, 200 iterations, tol 1e-5, <= 32 components, eigenvalue 1e-4;
 * motor clustering on 2,000 vectors; a module holding its 10 categories
 * stops categorising (Appendix A.2.1, IDRA_IM_FULL_STOP). The preset sets the state source,
 * motor clusters, reward, cell rule, exploration and Hebbian source. */
#ifndef IDRA_TEST_EXP2_AGENT_H
#define IDRA_TEST_EXP2_AGENT_H

#include "idra/agent.h"

#define EXP2_SAMPLES 100        /* S: samples per activation profile */
#define EXP2_MAX_MOVEMENTS 512  /* State-Action columns */

typedef struct exp2_desc {
  idra_agent_desc agent;
  idra_net_module_desc modules[3];
} exp2_desc;

/* Fills d for preset and seed; lo/hi are the 4 arm joints' limits (rad). */
void exp2_desc_make(exp2_desc *d, idra_motor_preset_id preset, uint64_t seed, const idra_s lo[4],
                    const idra_s hi[4]);

#endif
