/* k-means benchmarks (not tests): each measurement is printed next to a naive
 * plain-double loop doing the same work, timed in the same run, and the
 * ratio between them.
 *   online   idra_kmeans_update, 128 clusters x 32 dims, points that join
 *            (experiment 1 shape; target <= 1 us per point in the fixed build)
 *   query    idra_kmeans_activations, same shape
 *   batch    idra_kmeans_batch, 2,000 points x 16 dims -> 100 clusters
 *            (the thesis's motor clusters), against a naive Lloyd from the
 *            same start for the same number of passes
 * Run: meson test -C build --benchmark --verbose (or build/bench/bench_kmeans_fixed). */
#define _POSIX_C_SOURCE 200809L
#include <math.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

#include "bench_clock.h"

#include "idra/kmeans.h"
#include "idra/rng.h"

static volatile double sink;

/* ---- online ---------------------------------------------------------------- */

enum { OK = 128, OD = 32, ON = 20000 };

/* Naive online k-means in double: every distance, argmin, threshold, running mean. */
typedef struct naive_online {
  double c[OK][OD];
  uint32_t n[OK], count;
} naive_online;

static uint32_t naive_update(naive_online *m, const double *x, double thr2) {
  uint32_t best = 0;
  double bd = INFINITY;
  for (uint32_t i = 0; i < m->count; i++) {
    double d = 0;
    for (uint32_t j = 0; j < OD; j++) d += (x[j] - m->c[i][j]) * (x[j] - m->c[i][j]);
    if (d < bd) {
      bd = d;
      best = i;
    }
  }
  if (m->count == 0 || (bd >= thr2 && m->count < OK)) {
    best = m->count++;
    memcpy(m->c[best], x, sizeof m->c[best]);
    m->n[best] = 1;
  } else if (bd < thr2) {
    uint32_t n = ++m->n[best];
    for (uint32_t j = 0; j < OD; j++) m->c[best][j] += (x[j] - m->c[best][j]) / n;
  }
  return best;
}

static void unit_blob_points(idra_rng *r, const double *centres, double noise, idra_s *xs, double *xd, uint32_t n) {
  for (uint32_t t = 0; t < n; t++) {
    const double *c = centres + (t < OK ? t : idra_rng_below(r, OK)) * OD;
    double v[OD], n2 = 0;
    for (uint32_t j = 0; j < OD; j++) {
      v[j] = c[j] + (t < OK ? 0 : noise * idra_to_double(idra_rng_gauss(r)));
      n2 += v[j] * v[j];
    }
    for (uint32_t j = 0; j < OD; j++) {
      xs[t * OD + j] = idra_from_double(v[j] / sqrt(n2));
      xd[t * OD + j] = idra_to_double(xs[t * OD + j]);
    }
  }
}

static int bench_online(void) {
  static idra_s xs[ON * OD];
  static double xd[ON * OD], centres[OK * OD];
  static uint8_t buf[1 << 20];
  static naive_online naive;
  idra_rng r;
  idra_rng_seed(&r, 1, 1);
  for (uint32_t i = 0; i < OK * OD; i++) centres[i] = idra_to_double(idra_rng_gauss(&r));
  unit_blob_points(&r, centres, 0.1, xs, xd, ON); /* the first 128 points are the centres */

  const int reps = 5;
  double best_ours = INFINITY, best_naive = INFINITY, best_guarded = INFINITY;
  uint32_t joined = 0, founded = 0, mismatches = 0;
  for (int rep = 0; rep < reps; rep++) {
    for (int guarded = 0; guarded < 2; guarded++) {
      idra_arena a;
      idra_kmeans km;
      idra_kmeans_params p = idra_kmeans_default_params(OD, OK);
      if (guarded) p.min_centroid_distance = idra_from_double(0.3);
      if (idra_arena_init(&a, buf, sizeof buf) != IDRA_OK || idra_kmeans_init(&km, &p, &a) != IDRA_OK) return 1;
      uint32_t at[1] = {0};
      double t0 = bench_seconds();
      for (uint32_t t = 0; t < ON; t++) {
        idra_kmeans_outcome what;
        if (idra_kmeans_update(&km, xs + t * OD, at, &what) != IDRA_OK) return 1;
        if (rep == 0 && !guarded) {
          joined += what == IDRA_KMEANS_JOINED;
          founded += what == IDRA_KMEANS_FOUNDED;
        }
      }
      double dt = (bench_seconds() - t0) / ON;
      if (guarded)
        best_guarded = fmin(best_guarded, dt);
      else
        best_ours = fmin(best_ours, dt);
    }
    memset(&naive, 0, sizeof naive);
    double t0 = bench_seconds();
    for (uint32_t t = 0; t < ON; t++) sink = naive_update(&naive, xd + t * OD, 0.09);
    best_naive = fmin(best_naive, (bench_seconds() - t0) / ON);
  }
  /* The same decisions on the same stream (a sanity check of the reference). */
  {
    idra_arena a;
    idra_kmeans km;
    idra_kmeans_params p = idra_kmeans_default_params(OD, OK);
    if (idra_arena_init(&a, buf, sizeof buf) != IDRA_OK || idra_kmeans_init(&km, &p, &a) != IDRA_OK) return 1;
    memset(&naive, 0, sizeof naive);
    for (uint32_t t = 0; t < ON; t++) {
      uint32_t at;
      if (idra_kmeans_update(&km, xs + t * OD, &at, NULL) != IDRA_OK) return 1;
      mismatches += at != naive_update(&naive, xd + t * OD, 0.09);
    }
  }
  printf("online update %ux%u (%s): %.0f ns/point; naive double loop %.0f ns/point; ratio %.2f; "
         "target <= 1000 ns: %s\n",
         OK, OD, IDRA_SCALAR_NAME, best_ours * 1e9, best_naive * 1e9, best_ours / best_naive,
         best_ours <= 1e-6 ? "met" : "NOT met");
  printf("  stream: %u points, %u founded, %u joined; assignments differing from the naive loop: %u\n", ON,
         founded, joined, mismatches);
  printf("  with min_centroid_distance 0.3 (each join checked against every centroid): %.0f ns/point\n", best_guarded * 1e9);

  /* Activations of all 128 categories for one input. */
  idra_arena a;
  idra_kmeans km;
  idra_kmeans_params p = idra_kmeans_default_params(OD, OK);
  if (idra_arena_init(&a, buf, sizeof buf) != IDRA_OK || idra_kmeans_init(&km, &p, &a) != IDRA_OK) return 1;
  for (uint32_t t = 0; t < OK; t++)
    if (idra_kmeans_update(&km, xs + t * OD, NULL, NULL) != IDRA_OK) return 1;
  static idra_s y[OK];
  double best_act = INFINITY, best_nact = INFINITY;
  for (int rep = 0; rep < reps; rep++) {
    double t0 = bench_seconds();
    for (uint32_t t = 0; t < ON; t++) idra_kmeans_activations(&km, xs + t * OD, y);
    best_act = fmin(best_act, (bench_seconds() - t0) / ON);
    t0 = bench_seconds();
    for (uint32_t t = 0; t < ON; t++) {
      const double *x = xd + t * OD;
      double acc = 0;
      for (uint32_t i = 0; i < OK; i++) {
        double d = 0;
        for (uint32_t j = 0; j < OD; j++) d += (x[j] - naive.c[i][j]) * (x[j] - naive.c[i][j]);
        acc += exp(-d / (2 * 0.25));
      }
      sink = acc;
    }
    best_nact = fmin(best_nact, (bench_seconds() - t0) / ON);
  }
  printf("activations %ux%u (%s): %.0f ns/input; naive double loop %.0f ns/input; ratio %.2f\n", OK, OD,
         IDRA_SCALAR_NAME, best_act * 1e9, best_nact * 1e9, best_act / best_nact);
  return 0;
}

/* ---- batch ----------------------------------------------------------------- */

enum { BN = 2000, BD = 16, BK = 100 };

/* Naive Lloyd in double from the given start, for exactly `passes` passes. */
static void naive_lloyd(const double *x, const uint32_t *start, uint32_t passes, uint32_t *labels) {
  static double c[BK * BD], s[BK * BD];
  static uint32_t n[BK];
  for (uint32_t k = 0; k < BK; k++) memcpy(c + k * BD, x + start[k] * BD, BD * sizeof(double));
  for (uint32_t it = 0; it < passes; it++) {
    memset(s, 0, sizeof s);
    memset(n, 0, sizeof n);
    for (uint32_t i = 0; i < BN; i++) {
      uint32_t best = 0;
      double bd = INFINITY;
      for (uint32_t k = 0; k < BK; k++) {
        double d = 0;
        for (uint32_t j = 0; j < BD; j++) d += (x[i * BD + j] - c[k * BD + j]) * (x[i * BD + j] - c[k * BD + j]);
        if (d < bd) {
          bd = d;
          best = k;
        }
      }
      labels[i] = best;
      n[best]++;
      for (uint32_t j = 0; j < BD; j++) s[best * BD + j] += x[i * BD + j];
    }
    for (uint32_t k = 0; k < BK; k++)
      if (n[k])
        for (uint32_t j = 0; j < BD; j++) c[k * BD + j] = s[k * BD + j] / n[k];
  }
}

static int bench_batch(void) {
  static idra_s xs[BN * BD];
  static double xd[BN * BD], centres[25 * BD];
  static uint8_t buf[1 << 20], work[1 << 20];
  static uint32_t labels[BN], naive_labels[BN];
  idra_rng r;
  idra_rng_seed(&r, 2, 2);
  for (uint32_t i = 0; i < 25 * BD; i++) centres[i] = idra_to_double(idra_rng_uniform(&r, idra_from_int(-1), idra_from_int(1)));
  for (uint32_t i = 0; i < BN; i++) {
    uint32_t c = idra_rng_below(&r, 25);
    for (uint32_t j = 0; j < BD; j++) {
      xs[i * BD + j] = idra_from_double(centres[c * BD + j] + 0.3 * idra_to_double(idra_rng_gauss(&r)));
      xd[i * BD + j] = idra_to_double(xs[i * BD + j]);
    }
  }
  idra_kmeans_params p = idra_kmeans_default_params(BD, BK);
  idra_kmeans_batch_params bp = {BK, 300, NULL};
  idra_kmeans_batch_report rep = {0, 0, 0, 0};
  uint32_t start[BK];
  double best = INFINITY, best_pp = INFINITY, best_naive = INFINITY;
  for (int trial = 0; trial < 3; trial++) {
    idra_arena a, ws;
    idra_kmeans km;
    if (idra_arena_init(&a, buf, sizeof buf) != IDRA_OK || idra_kmeans_init(&km, &p, &a) != IDRA_OK ||
        idra_arena_init(&ws, work, sizeof work) != IDRA_OK)
      return 1;
    idra_rng seed, copy;
    idra_rng_seed(&seed, 7, 7);
    copy = seed;
    double t0 = bench_seconds();
    if (idra_kmeans_plusplus(xs, BN, BD, BK, &copy, &ws, start) != IDRA_OK) return 1;
    best_pp = fmin(best_pp, bench_seconds() - t0);
    t0 = bench_seconds();
    int st = idra_kmeans_batch(&km, xs, BN, &bp, &seed, &ws, labels, &rep);
    if (st != IDRA_OK && st != IDRA_ENOCONV) return 1;
    best = fmin(best, bench_seconds() - t0);
    t0 = bench_seconds();
    naive_lloyd(xd, start, rep.iterations, naive_labels);
    best_naive = fmin(best_naive, bench_seconds() - t0);
  }
  uint32_t differ = 0;
  for (uint32_t i = 0; i < BN; i++) differ += labels[i] != naive_labels[i];
  double per = best / ((double)rep.iterations * BN);
  printf("batch %u x %u -> %u (%s): %.2f ms (k-means++ %.2f ms, %u passes, %s, %u re-seeded) = %.0f ns per point "
         "per pass; naive double Lloyd, same start and passes: %.2f ms; ratio %.2f; labels differing: %u\n",
         BN, BD, BK, IDRA_SCALAR_NAME, best * 1e3, best_pp * 1e3, rep.iterations,
         rep.converged ? "converged" : "not converged", rep.reseeded, per * 1e9, best_naive * 1e3, best / best_naive,
         differ);
  return 0;
}

int main(void) {
  if (bench_online() || bench_batch()) {
    fprintf(stderr, "bench_kmeans: a library call failed\n");
    return 1;
  }
  return 0;
}
