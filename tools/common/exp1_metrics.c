#include "exp1_metrics.h"

#include <stdlib.h>
#include <string.h>

static double ratio(double num, double den) { return num / (den > EXP1_FLOOR ? den : EXP1_FLOOR); }

void exp1_metrics_compute(const exp1_step *steps, size_t n, double baseline_share, exp1_metrics *out) {
  memset(out, 0, sizeof *out);
  double sum_p[3] = {0}, sum_o[3] = {0}, onto[3] = {0};
  uint32_t count_by_fovea[3] = {0};
  uint32_t before = 0; /* categories before the current phase began */
  int last_phase = 0;
  uint32_t last_categories = 0;
  for (size_t i = 0; i < n; i++) {
    const exp1_step *s = &steps[i];
    if (s->phase < 1 || s->phase > 3) continue;
    int ph = s->phase - 1;
    if (s->phase != last_phase) {
      before = last_categories;
      last_phase = s->phase;
    }
    out->steps[ph]++;
    sum_p[ph] += s->phylogenetic;
    sum_o[ph] += s->ontogenetic;
    out->categories_created[ph] = s->categories > before ? s->categories - before : 0;
    last_categories = s->categories;
    if (ph == 2 && (unsigned)s->fovea <= EXP1_FOVEA_OTHER) {
      count_by_fovea[s->fovea]++;
      onto[s->fovea] += s->ontogenetic;
    }
  }
  for (int ph = 0; ph < 3; ph++) {
    if (!out->steps[ph]) continue;
    out->mean_phylogenetic[ph] = sum_p[ph] / out->steps[ph];
    out->mean_ontogenetic[ph] = sum_o[ph] / out->steps[ph];
  }
  out->p3_none = count_by_fovea[EXP1_FOVEA_NONE];
  out->p3_star = count_by_fovea[EXP1_FOVEA_STAR];
  out->p3_other = count_by_fovea[EXP1_FOVEA_OTHER];
  if (out->p3_none) out->p3_onto_none = onto[EXP1_FOVEA_NONE] / out->p3_none;
  if (out->p3_star) out->p3_onto_star = onto[EXP1_FOVEA_STAR] / out->p3_star;
  if (out->p3_other) out->p3_onto_other = onto[EXP1_FOVEA_OTHER] / out->p3_other;
  out->r1 = ratio(out->p3_onto_star, out->p3_onto_none);
  out->r3 = ratio(out->p3_onto_star, out->p3_onto_other);
  if (out->steps[2]) out->star_share = (double)out->p3_star / out->steps[2];
  out->baseline_share = baseline_share;
  out->r2 = baseline_share > 0 ? out->star_share / baseline_share : 0;
}

static int cmp_double(const void *a, const void *b) {
  double x = *(const double *)a, y = *(const double *)b;
  return (x > y) - (x < y);
}

void exp1_metrics_r4(exp1_metrics *m, int n_other) {
  uint32_t n3 = m->p3_star + m->p3_other + m->p3_none;
  if (n_other <= 0 || n3 == 0) {
    m->r4 = 0;
    return;
  }
  double other = (double)m->p3_other / n3 / n_other;
  m->r4 = m->star_share / (other > EXP1_SHARE_FLOOR ? other : EXP1_SHARE_FLOOR);
}

double exp1_median(const double *v, size_t n) {
  if (n == 0) return 0;
  double *c = malloc(n * sizeof *c);
  if (!c) return 0;
  memcpy(c, v, n * sizeof *c);
  qsort(c, n, sizeof *c, cmp_double);
  double m = n % 2 ? c[n / 2] : 0.5 * (c[n / 2 - 1] + c[n / 2]);
  free(c);
  return m;
}
