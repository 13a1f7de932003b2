/* Which of an Intentional Module's two signals a consumer reads (thesis
 * §3.1.3): the relevant signal r = max(phylogenetic, ontogenetic), or the
 * phylogenetic (instinct) signal alone. One enum for every choice of it:
 * the Hebbian learning signal of the modules (idra/im.h) and the reward of
 * a dynamic behavior (idra/motor.h). */
#ifndef IDRA_SIGNAL_H
#define IDRA_SIGNAL_H

#ifdef __cplusplus
extern "C" {
#endif

typedef enum idra_signal_source {
  IDRA_SIGNAL_RELEVANT = 0,     /* r (thesis default) */
  IDRA_SIGNAL_PHYLOGENETIC = 1, /* the phylogenetic input */
} idra_signal_source;

#ifdef __cplusplus
}
#endif
#endif
