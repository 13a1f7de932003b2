/* The metrics of experiment 1 (DESIGN.md §6), computed the same way for the
 * synthetic toy world (test/) and for the simulator logs (idra-report), from
 * one record per step.
 *   categories created per phase;
 *   R1 learned-goal signal: phase-3 mean ontogenetic signal on steps with the
 *      black star at the fovea / on steps with no shape at the fovea
 *      (denominator floored at 0.01);
 *   R2 dwell: share of phase-3 steps with the star at the fovea / the same
 *      share over a no-learning baseline walk (relevant = 0), given by the
 *      caller because it depends on the gaze behaviour and the view geometry;
 *   R3 shape selectivity: phase-3 mean ontogenetic signal with the star at
 *      the fovea / with any other black shape at the fovea (floored at 0.01);
 *   R4 no credit for staring (issue 13): phase-3 share of steps with the
 *      target at the fovea / the mean share of each other shape of the
 *      board (their summed share / their number, floored at 1/1000): a gaze
 *      that dwells on every shape alike scores 1, however long it dwells.
 * "The star" is the experiment's target: the shape kind of the instinct
 * board (the thesis's star by default).
 * "At the fovea" (a shape's centre within 1/6 of the view width of the view
 * centre) is decided by the caller, who knows the geometry. */
#ifndef IDRA_TOOLS_EXP1_METRICS_H
#define IDRA_TOOLS_EXP1_METRICS_H

#include <stddef.h>
#include <stdint.h>

/* What is at the fovea on a step. */
typedef enum exp1_fovea {
  EXP1_FOVEA_NONE = 0,  /* no shape centre within the fovea radius */
  EXP1_FOVEA_STAR = 1,  /* the star (black on board A, coloured on board B) */
  EXP1_FOVEA_OTHER = 2, /* any other shape */
} exp1_fovea;

/* One step of a run. */
typedef struct exp1_step {
  int phase;           /* 1, 2 or 3 (anything else is ignored) */
  exp1_fovea fovea;
  double phylogenetic; /* [0, 1] */
  double ontogenetic;  /* [0, 1] */
  uint32_t categories; /* categories existing after the step */
} exp1_step;

/* Denominators of R1 and R3 are floored at this. */
#define EXP1_FLOOR 0.01

typedef struct exp1_metrics {
  uint32_t steps[3];              /* steps per phase */
  uint32_t categories_created[3]; /* per phase: count at its end minus count before it */
  double mean_phylogenetic[3];
  double mean_ontogenetic[3];
  uint32_t p3_star, p3_other, p3_none; /* phase-3 steps by fovea content */
  double p3_onto_star, p3_onto_other, p3_onto_none; /* phase-3 mean ontogenetic by fovea content (0 if none) */
  double star_share;     /* phase-3 share of steps with the star at the fovea */
  double baseline_share; /* the caller's baseline share */
  double r1, r2, r3;
  double r4;             /* set by exp1_metrics_r4 (0 until then) */
} exp1_metrics;

/* Denominator floor of R4 (a share of steps). */
#define EXP1_SHARE_FLOOR 0.001

/* Computes the metrics of n steps (in step order). baseline_share <= 0 makes
 * r2 zero. */
void exp1_metrics_compute(const exp1_step *steps, size_t n, double baseline_share, exp1_metrics *out);

/* R4 of computed metrics for a phase-3 board with n_other shapes besides
 * the target (0 when the board has none). */
void exp1_metrics_r4(exp1_metrics *m, int n_other);

/* Median of n values (sorts a copy; 0 for n == 0). */
double exp1_median(const double *v, size_t n);

#endif
