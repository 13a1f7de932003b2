/* Bounded k-means: online updates against a naive double-precision
 * reference on seeded streams, every online limit on hand-made cases,
 * queries (distances, nearest, activations), clamping, save/restore, batch
 * Lloyd against a naive Lloyd from the same k-means++ init, empty clusters,
 * the D^2 weighting of k-means++, and every error code. */
#include "test_util.h"

#include "idra/kmeans.h"
#include "idra/rng.h"

static _Alignas(16) uint8_t arena_buf[1 << 22];
static _Alignas(16) uint8_t work_buf[1 << 20];

#define MAXK 128
#define MAXD 32
#define MAXN 2000

/* Squared Euclidean distance in double of two idra_s vectors. */
static double ref_d2(const idra_s *a, const idra_s *b, uint32_t n) {
  double s = 0;
  for (uint32_t j = 0; j < n; j++) s += (D(a[j]) - D(b[j])) * (D(a[j]) - D(b[j]));
  return s;
}

/* A cluster sum in input units. */
static double sum_real(idra_kmeans_sum s) { return PER_BUILD((double)s / 65536.0, (double)s); }

static double ref_metric2(const idra_kmeans_params *p, double d2) {
  return p->metric == IDRA_KMEANS_RMS ? d2 / p->dim : d2;
}

/* ---- the naive online reference ------------------------------------------ */

typedef struct ref_km {
  idra_kmeans_params p;
  uint32_t count;
  double sums[MAXK][MAXD];
  uint32_t counts[MAXK];
  idra_s centroids[MAXK][MAXD]; /* the stored (quantised) means */
  double margin;                /* smallest relative distance of a decision to its boundary */
} ref_km;

static void ref_note(ref_km *r, double a, double b) {
  double scale = fabs(a) + fabs(b) + 1e-300;
  double m = fabs(a - b) / scale;
  if (m < r->margin) r->margin = m;
}

static void ref_absorb(ref_km *r, uint32_t c, const idra_s *x) {
  r->counts[c]++;
  for (uint32_t j = 0; j < r->p.dim; j++) {
    r->sums[c][j] += D(x[j]);
    r->centroids[c][j] = S(r->sums[c][j] / r->counts[c]);
  }
}

/* Appendix C DoKMeans(Point) with the bounds of idra/kmeans.h, in double. */
static idra_kmeans_outcome ref_update(ref_km *r, const idra_s *x, uint32_t *at) {
  const idra_kmeans_params *p = &r->p;
  uint32_t dim = p->dim;
  if (r->count == 0) {
    *at = r->count++;
    ref_absorb(r, *at, x);
    return IDRA_KMEANS_FOUNDED;
  }
  double best = 1e300, second = 1e300;
  uint32_t b = 0;
  for (uint32_t i = 0; i < r->count; i++) {
    double d = ref_d2(x, r->centroids[i], dim);
    if (d < best) {
      second = best;
      best = d;
      b = i;
    } else if (d < second) {
      second = d;
    }
  }
  if (r->count > 1) ref_note(r, best, second);
  *at = b;
  double m2 = ref_metric2(p, best), thr2 = D(p->threshold) * D(p->threshold);
  double min2 = D(p->min_centroid_distance) * D(p->min_centroid_distance);
  ref_note(r, m2, thr2);
  if (min2 > 0) ref_note(r, m2, min2);
  if (m2 < thr2) {
    if (p->max_points && r->counts[b] >= p->max_points) return IDRA_KMEANS_FULL;
    idra_s t[MAXD];
    for (uint32_t j = 0; j < dim; j++) t[j] = S((r->sums[b][j] + D(x[j])) / (r->counts[b] + 1));
    if (min2 > 0)
      for (uint32_t i = 0; i < r->count; i++) {
        if (i == b) continue;
        double m = ref_metric2(p, ref_d2(t, r->centroids[i], dim));
        ref_note(r, m, min2);
        if (m < min2) return IDRA_KMEANS_TOO_CLOSE;
      }
    ref_absorb(r, b, x);
    return IDRA_KMEANS_JOINED;
  }
  if (r->count == p->max_clusters) return IDRA_KMEANS_AT_CAPACITY;
  if (m2 < min2) return IDRA_KMEANS_TOO_CLOSE;
  *at = r->count++;
  ref_absorb(r, *at, x);
  return IDRA_KMEANS_FOUNDED;
}

/* A point of a blob stream: one of m hidden centres plus Gaussian noise;
 * L2-normalised when unit is set. */
static void blob_point(idra_rng *r, const double *centres, uint32_t m, uint32_t dim, double noise, int unit,
                       idra_s *out) {
  uint32_t c = idra_rng_below(r, m);
  double v[MAXD], n2 = 0;
  for (uint32_t j = 0; j < dim; j++) {
    v[j] = centres[c * dim + j] + noise * D(idra_rng_gauss(r));
    n2 += v[j] * v[j];
  }
  for (uint32_t j = 0; j < dim; j++) out[j] = S(unit ? v[j] / sqrt(n2) : v[j]);
}

static void random_centres(idra_rng *r, double *centres, uint32_t m, uint32_t dim, double scale) {
  for (uint32_t i = 0; i < m * dim; i++) centres[i] = scale * (2 * D(idra_rng_uniform01(r)) - 1);
}

static void init_km(idra_kmeans *km, const idra_kmeans_params *p, idra_arena *a) {
  assert_int_equal(idra_arena_init(a, arena_buf, sizeof arena_buf), IDRA_OK);
  assert_int_equal(idra_kmeans_init(km, p, a), IDRA_OK);
}

/* Runs n points through the clusterer and the reference; compares every
 * step and the final state; returns which outcomes occurred (bit mask). */
static unsigned run_against_reference(const idra_kmeans_params *p, uint64_t seed, uint32_t n, uint32_t hidden,
                                      double noise, int unit) {
  static ref_km ref;
  memset(&ref, 0, sizeof ref);
  ref.p = *p;
  ref.margin = 1;
  idra_kmeans km;
  idra_arena a;
  init_km(&km, p, &a);
  idra_rng r;
  idra_rng_seed(&r, seed, 17);
  double centres[16 * MAXD];
  random_centres(&r, centres, hidden, p->dim, 1.0);
  unsigned seen = 0;
  for (uint32_t t = 0; t < n; t++) {
    idra_s x[MAXD];
    blob_point(&r, centres, hidden, p->dim, noise, unit, x);
    uint32_t at = 99, want_at;
    idra_kmeans_outcome what;
    assert_int_equal(idra_kmeans_update(&km, x, &at, &what), IDRA_OK);
    idra_kmeans_outcome want = ref_update(&ref, x, &want_at);
    if (what != want || at != want_at)
      fail_msg("step %u: outcome %d at %u, reference %d at %u (margin %.3g)", t, what, at, want, want_at,
               ref.margin);
    seen |= 1u << what;
  }
  /* A decision this close to its boundary would not be a fair comparison. */
  if (!(ref.margin > PER_BUILD(1e-9, 1e-4))) fail_msg("stream too close to a boundary: margin %.3g", ref.margin);
  assert_int_equal(km.count, ref.count);
  for (uint32_t i = 0; i < p->max_clusters; i++) {
    assert_int_equal(km.counts[i], i < ref.count ? ref.counts[i] : 0);
    for (uint32_t j = 0; j < p->dim; j++) {
      idra_s c = km.centroids[i * p->dim + j];
      if (i >= ref.count) {
        assert_int_equal(c, 0);
        continue;
      }
      /* Fixed: the correctly rounded mean, bit for bit. */
      assert_close(D(c), D(ref.centroids[i][j]), PER_BUILD(0, 1e-6));
      assert_close(sum_real(km.sums[i * p->dim + j]), ref.sums[i][j], PER_BUILD(0, 1e-9 * ref.counts[i]));
    }
  }
  return seen;
}

static idra_kmeans_params make_params(uint32_t dim, uint32_t max_clusters, uint32_t max_points,
                                      idra_kmeans_metric metric, double threshold, double min_distance) {
  idra_kmeans_params p = idra_kmeans_default_params(dim, max_clusters);
  p.max_points = max_points;
  p.metric = metric;
  p.threshold = S(threshold);
  p.min_centroid_distance = S(min_distance);
  return p;
}

/* Smallest pairwise centroid distance (metric units) of a clusterer. */
static double min_pair_distance(const idra_kmeans *km) {
  double best = 1e300;
  for (uint32_t i = 0; i < km->count; i++)
    for (uint32_t j = i + 1; j < km->count; j++) {
      double d2 = ref_d2(km->centroids + i * km->params.dim, km->centroids + j * km->params.dim, km->params.dim);
      best = fmin(best, sqrt(ref_metric2(&km->params, d2)));
    }
  return best;
}

static void online_streams_match_reference(void **state) {
  (void)state;
  unsigned seen = 0;
  /* 2-D blobs, Euclidean 0.3, room for 8 clusters: founds, joins, fills up. */
  idra_kmeans_params p = make_params(2, 8, 0, IDRA_KMEANS_EUCLIDEAN, 0.3, 0);
  seen |= run_against_reference(&p, 1, 600, 12, 0.12, 0);
  /* Experiment 1: L2-normalised 32-d projections, 128 categories. */
  p = make_params(32, 128, 0, IDRA_KMEANS_EUCLIDEAN, 0.3, 0);
  seen |= run_against_reference(&p, 2, 1500, 16, 0.05, 1);
  /* Experiment 2 settings: RMS 0.28, 10 clusters, 20 points each, min distance 0.3. */
  p = make_params(6, 10, 20, IDRA_KMEANS_RMS, 0.28, 0.3);
  seen |= run_against_reference(&p, 3, 800, 12, 0.15, 0);
  /* Min distance below the threshold: only joins can be refused. */
  p = make_params(7, 16, 0, IDRA_KMEANS_RMS, 0.25, 0.2);
  seen |= run_against_reference(&p, 4, 800, 10, 0.2, 0);
  for (int o = IDRA_KMEANS_JOINED; o <= IDRA_KMEANS_TOO_CLOSE; o++)
    if (!(seen & (1u << o))) fail_msg("outcome %d never happened", o);
}

static void min_centroid_distance_is_never_violated(void **state) {
  (void)state;
  idra_kmeans_params p = make_params(3, 40, 0, IDRA_KMEANS_EUCLIDEAN, 0.25, 0.4);
  idra_kmeans km;
  idra_arena a;
  init_km(&km, &p, &a);
  idra_rng r;
  idra_rng_seed(&r, 8, 8);
  unsigned refused = 0;
  for (int t = 0; t < 3000; t++) {
    idra_s x[3];
    for (int j = 0; j < 3; j++) x[j] = idra_rng_uniform(&r, S(-1), S(1));
    idra_kmeans_outcome what;
    assert_int_equal(idra_kmeans_update(&km, x, NULL, &what), IDRA_OK);
    refused += what == IDRA_KMEANS_TOO_CLOSE;
  }
  assert_true(km.count > 10);
  assert_true(refused > 0);
  assert_true(min_pair_distance(&km) >= 0.4 - PER_BUILD(FIXED_LSB, 1e-6));
}

/* Updates km with a 2-D point; checks what happened and where. */
static void put2(idra_kmeans *km, double x0, double x1, idra_kmeans_outcome want, uint32_t want_at) {
  idra_s x[2] = {S(x0), S(x1)};
  uint32_t at = 1234;
  idra_kmeans_outcome what;
  assert_int_equal(idra_kmeans_update(km, x, &at, &what), IDRA_OK);
  if (what != want || at != want_at)
    fail_msg("(%g, %g): outcome %d at %u, expected %d at %u", x0, x1, what, at, want, want_at);
}

static void threshold_is_strict_and_joins_average(void **state) {
  (void)state;
  idra_kmeans_params p = make_params(2, 4, 0, IDRA_KMEANS_EUCLIDEAN, 0.5, 0);
  idra_kmeans km;
  idra_arena a;
  init_km(&km, &p, &a);
  put2(&km, 0, 0, IDRA_KMEANS_FOUNDED, 0);
  put2(&km, 0.5, 0, IDRA_KMEANS_FOUNDED, 1); /* exactly at the threshold: not "below" */
  put2(&km, 0.125, 0, IDRA_KMEANS_JOINED, 0);
  put2(&km, 0.375, 0.25, IDRA_KMEANS_JOINED, 1);
  assert_int_equal(km.count, 2);
  assert_int_equal(km.counts[0], 2);
  assert_int_equal(km.counts[1], 2);
  assert_true(km.centroids[0] == S(0.0625) && km.centroids[1] == 0);
  assert_true(km.centroids[2] == S(0.4375) && km.centroids[3] == S(0.125));
  assert_int_equal(km.counts[2], 0); /* unused entries stay zero */
  assert_int_equal(km.centroids[4], 0);
}

static void full_set_of_clusters_only_assigns(void **state) {
  (void)state;
  idra_kmeans_params p = make_params(2, 2, 0, IDRA_KMEANS_EUCLIDEAN, 0.5, 0);
  idra_kmeans km;
  idra_arena a;
  init_km(&km, &p, &a);
  put2(&km, 0, 0, IDRA_KMEANS_FOUNDED, 0);
  put2(&km, 2, 0, IDRA_KMEANS_FOUNDED, 1);
  put2(&km, 1.25, 0, IDRA_KMEANS_AT_CAPACITY, 1);
  put2(&km, -3, 0, IDRA_KMEANS_AT_CAPACITY, 0);
  assert_int_equal(km.count, 2);
  assert_int_equal(km.counts[0] + km.counts[1], 2);
  assert_true(km.centroids[0] == 0 && km.centroids[2] == S(2));
  put2(&km, 1.75, 0, IDRA_KMEANS_JOINED, 1); /* joining still works */
}

static void full_cluster_stops_moving_but_answers(void **state) {
  (void)state;
  idra_kmeans_params p = make_params(2, 4, 2, IDRA_KMEANS_EUCLIDEAN, 0.5, 0);
  idra_kmeans km;
  idra_arena a;
  init_km(&km, &p, &a);
  put2(&km, 0, 0, IDRA_KMEANS_FOUNDED, 0);
  put2(&km, 0.25, 0, IDRA_KMEANS_JOINED, 0);
  put2(&km, 0.125, 0.125, IDRA_KMEANS_FULL, 0);
  put2(&km, 0, 0.25, IDRA_KMEANS_FULL, 0);
  assert_int_equal(km.counts[0], 2);
  assert_true(km.centroids[0] == S(0.125) && km.centroids[1] == 0);
  put2(&km, 1, 1, IDRA_KMEANS_FOUNDED, 1); /* a far point still founds */
}

static void min_distance_refuses_foundings_and_joins(void **state) {
  (void)state;
  idra_kmeans_params p = make_params(2, 8, 0, IDRA_KMEANS_EUCLIDEAN, 0.3, 0.5);
  idra_kmeans km;
  idra_arena a;
  init_km(&km, &p, &a);
  put2(&km, 0, 0, IDRA_KMEANS_FOUNDED, 0);
  put2(&km, 0.375, 0, IDRA_KMEANS_TOO_CLOSE, 0); /* beyond 0.3, within 0.5: not founded */
  put2(&km, 0.5625, 0, IDRA_KMEANS_FOUNDED, 1);
  /* Joining cluster 0 would move it to 0.125, 0.4375 from cluster 1. */
  put2(&km, 0.25, 0, IDRA_KMEANS_TOO_CLOSE, 0);
  put2(&km, -0.25, 0, IDRA_KMEANS_JOINED, 0);
  assert_int_equal(km.count, 2);
  assert_int_equal(km.counts[0], 2);
  assert_true(km.centroids[0] == S(-0.125) && km.centroids[2] == S(0.5625));
}

static void rms_metric_is_per_element(void **state) {
  (void)state;
  const idra_s zero[4] = {0}, q[4] = {S(0.25), S(0.25), S(0.25), S(0.25)};
  idra_kmeans_params pe = make_params(4, 4, 0, IDRA_KMEANS_EUCLIDEAN, 0.3, 0);
  idra_kmeans_params pr = make_params(4, 4, 0, IDRA_KMEANS_RMS, 0.3, 0);
  idra_kmeans ke, kr;
  idra_arena a;
  assert_int_equal(idra_arena_init(&a, arena_buf, sizeof arena_buf), IDRA_OK);
  assert_int_equal(idra_kmeans_init(&ke, &pe, &a), IDRA_OK);
  assert_int_equal(idra_kmeans_init(&kr, &pr, &a), IDRA_OK);
  idra_kmeans_outcome what;
  assert_int_equal(idra_kmeans_update(&ke, zero, NULL, &what), IDRA_OK);
  assert_int_equal(idra_kmeans_update(&kr, zero, NULL, &what), IDRA_OK);
  idra_s d;
  assert_int_equal(idra_kmeans_nearest(&ke, q, NULL, &d), IDRA_OK);
  assert_true(d == S(0.5));
  assert_int_equal(idra_kmeans_nearest(&kr, q, NULL, &d), IDRA_OK);
  assert_true(d == S(0.25));
  assert_int_equal(idra_kmeans_update(&ke, q, NULL, &what), IDRA_OK);
  assert_int_equal(what, IDRA_KMEANS_FOUNDED);
  assert_int_equal(idra_kmeans_update(&kr, q, NULL, &what), IDRA_OK);
  assert_int_equal(what, IDRA_KMEANS_JOINED);
}

#define GUARD S(77.25)

static void distances_nearest_and_activations(void **state) {
  (void)state;
  idra_kmeans_params p = make_params(5, 6, 0, IDRA_KMEANS_EUCLIDEAN, 0.3, 0);
  idra_kmeans km;
  idra_arena a;
  init_km(&km, &p, &a);
  idra_s d[7], y[7];
  idra_s x[5] = {S(0.1), S(-0.2), S(0.3), S(0), S(0.05)};
  for (int i = 0; i < 7; i++) d[i] = y[i] = GUARD;
  assert_int_equal(idra_kmeans_nearest(&km, x, NULL, NULL), IDRA_ESTATE);
  assert_int_equal(idra_kmeans_distances(&km, x, d), 0);
  assert_true(d[0] == GUARD);
  idra_kmeans_activations(&km, x, y);
  for (int i = 0; i < 6; i++) assert_true(y[i] == 0);
  assert_true(y[6] == GUARD);

  idra_rng r;
  idra_rng_seed(&r, 3, 3);
  for (int c = 0; c < 4; c++) {
    idra_s v[5];
    for (int j = 0; j < 5; j++) v[j] = idra_rng_uniform(&r, S(-1), S(1));
    idra_kmeans_outcome what;
    assert_int_equal(idra_kmeans_update(&km, v, NULL, &what), IDRA_OK);
  }
  assert_int_equal(km.count, 4);
  for (int trial = 0; trial < 50; trial++) {
    for (int j = 0; j < 5; j++) x[j] = idra_rng_uniform(&r, S(-1), S(1));
    for (int i = 0; i < 7; i++) d[i] = y[i] = GUARD;
    assert_int_equal(idra_kmeans_distances(&km, x, d), 4);
    assert_true(d[4] == GUARD);
    idra_kmeans_activations(&km, x, y);
    assert_true(y[6] == GUARD);
    double best = 1e300;
    uint32_t best_i = 0;
    for (uint32_t i = 0; i < 4; i++) {
      double dist = sqrt(ref_d2(x, km.centroids + i * 5, 5));
      assert_close(D(d[i]), dist, PER_BUILD(FIXED_LSB, 1e-6));
      assert_close(D(y[i]), exp(-dist * dist / (2 * 0.25)), PER_BUILD(4 * FIXED_LSB, 1e-6));
      assert_true(y[i] >= 0 && y[i] <= IDRA_ONE);
      if (dist < best) {
        best = dist;
        best_i = i;
      }
    }
    assert_true(y[4] == 0 && y[5] == 0);
    uint32_t at;
    idra_s nd;
    assert_int_equal(idra_kmeans_nearest(&km, x, &at, &nd), IDRA_OK);
    assert_int_equal(at, best_i);
    assert_true(nd == d[best_i]);
  }
  /* 1 at a centroid, falling along a ray away from it. */
  idra_s prev = IDRA_ONE;
  for (int step = 0; step <= 60; step++) {
    idra_s v[5];
    for (int j = 0; j < 5; j++) v[j] = idra_add(km.centroids[j], idra_mul_int(S(0.01), step));
    idra_kmeans_activations(&km, v, y);
    if (step == 0) assert_true(y[0] == IDRA_ONE);
    assert_true(y[0] <= prev);
    prev = y[0];
  }
  assert_true(prev < S(0.05));
}

static void activation_functions_and_ties(void **state) {
  (void)state;
  idra_kmeans_params p = make_params(2, 4, 0, IDRA_KMEANS_EUCLIDEAN, 0.5, 0);
  for (int i = 0; i <= 100; i++) {
    double dist = 0.02 * i;
    p.activation = IDRA_KMEANS_GAUSSIAN;
    assert_close(D(idra_kmeans_activation(&p, S(dist))), exp(-dist * dist / 0.5), PER_BUILD(3 * FIXED_LSB, 1e-6));
    p.activation = IDRA_KMEANS_LINEAR;
    assert_close(D(idra_kmeans_activation(&p, S(dist))), fmax(0, 1 - dist / 0.5), PER_BUILD(FIXED_LSB, 1e-6));
  }
  p.activation = IDRA_KMEANS_GAUSSIAN;
  assert_close(D(idra_kmeans_activation(&p, S(0.5))), exp(-0.5), PER_BUILD(FIXED_LSB, 1e-6));
  /* Equidistant clusters: the lowest index wins. */
  idra_kmeans km;
  idra_arena a;
  init_km(&km, &p, &a);
  put2(&km, 0.5, 0, IDRA_KMEANS_FOUNDED, 0);
  put2(&km, -0.5, 0, IDRA_KMEANS_FOUNDED, 1);
  put2(&km, 0, 0.75, IDRA_KMEANS_FOUNDED, 2);
  idra_s x[2] = {0, 0};
  uint32_t at = 9;
  assert_int_equal(idra_kmeans_nearest(&km, x, &at, NULL), IDRA_OK);
  assert_int_equal(at, 0);
  put2(&km, 0, 0, IDRA_KMEANS_FOUNDED, 3);
}

static void out_of_range_elements_are_clamped(void **state) {
  (void)state;
  idra_kmeans_params p = make_params(3, 4, 0, IDRA_KMEANS_EUCLIDEAN, 0.5, 0);
  idra_kmeans km;
  idra_arena a;
  init_km(&km, &p, &a);
  idra_s x[3] = {S(5000), S(-5000), S(0.5)};
  idra_kmeans_outcome what;
  assert_int_equal(idra_kmeans_update(&km, x, NULL, &what), IDRA_OK);
  assert_true(km.centroids[0] == IDRA_KMEANS_RANGE && km.centroids[1] == -IDRA_KMEANS_RANGE);
  idra_s y[4], d;
  idra_s edge[3] = {S(1024), S(-1030), S(0.5)};
  assert_int_equal(idra_kmeans_nearest(&km, edge, NULL, &d), IDRA_OK);
  assert_true(d == 0);
  idra_kmeans_activations(&km, edge, y);
  assert_true(y[0] == IDRA_ONE);

  /* The widest case: 1,024 elements at opposite ends of the range. The
   * fixed build's exact 64-bit sums must neither wrap nor lose the order. */
  static idra_s lo[IDRA_KMEANS_MAX_DIM], mid[IDRA_KMEANS_MAX_DIM], hi[IDRA_KMEANS_MAX_DIM];
  for (int j = 0; j < IDRA_KMEANS_MAX_DIM; j++) {
    lo[j] = IDRA_S_MIN;
    mid[j] = S(10);
    hi[j] = IDRA_S_MAX;
  }
  idra_kmeans_params pw = make_params(IDRA_KMEANS_MAX_DIM, 2, 0, IDRA_KMEANS_EUCLIDEAN, 1, 0);
  init_km(&km, &pw, &a);
  assert_int_equal(idra_kmeans_update(&km, lo, NULL, &what), IDRA_OK);
  assert_int_equal(idra_kmeans_update(&km, mid, NULL, &what), IDRA_OK);
  assert_int_equal(what, IDRA_KMEANS_FOUNDED);
  uint32_t at;
  assert_int_equal(idra_kmeans_nearest(&km, hi, &at, &d), IDRA_OK);
  assert_int_equal(at, 1);
  assert_close(D(d), 32 * (D(IDRA_KMEANS_RANGE) - 10), PER_BUILD(FIXED_LSB, 0.01));
  idra_s dd[2];
  assert_int_equal(idra_kmeans_distances(&km, hi, dd), 2);
  assert_true(dd[0] == PER_BUILD(IDRA_S_MAX, 65536.0f)); /* 65,536 saturates in Q16.16 */
  pw.metric = IDRA_KMEANS_RMS;
  init_km(&km, &pw, &a);
  assert_int_equal(idra_kmeans_update(&km, lo, NULL, &what), IDRA_OK);
  assert_int_equal(idra_kmeans_nearest(&km, hi, NULL, &d), IDRA_OK);
  assert_close(D(d), 2 * D(IDRA_KMEANS_RANGE), PER_BUILD(FIXED_LSB, 1e-3));
}

static void state_restores_and_carries_on(void **state) {
  (void)state;
  idra_kmeans_params p = make_params(4, 12, 30, IDRA_KMEANS_RMS, 0.3, 0.2);
  idra_kmeans k1, k2;
  idra_arena a;
  assert_int_equal(idra_arena_init(&a, arena_buf, sizeof arena_buf), IDRA_OK);
  assert_int_equal(idra_kmeans_init(&k1, &p, &a), IDRA_OK);
  assert_int_equal(idra_kmeans_init(&k2, &p, &a), IDRA_OK);
  idra_rng r;
  idra_rng_seed(&r, 21, 4);
  double centres[8 * 4];
  random_centres(&r, centres, 8, 4, 1.0);
  idra_s x[4];
  for (int t = 0; t < 300; t++) {
    blob_point(&r, centres, 8, 4, 0.2, 0, x);
    assert_int_equal(idra_kmeans_update(&k1, x, NULL, NULL), IDRA_OK);
  }
  /* A copy of the plain arrays is the whole state. */
  static idra_kmeans_sum sums[12 * 4];
  static uint32_t counts[12];
  memcpy(sums, k1.sums, sizeof sums);
  memcpy(counts, k1.counts, sizeof counts);
  assert_int_equal(idra_kmeans_restore(&k2, k1.count, sums, counts), IDRA_OK);
  assert_memory_equal(k2.centroids, k1.centroids, 12 * 4 * sizeof(idra_s));
  for (int t = 0; t < 200; t++) {
    blob_point(&r, centres, 8, 4, 0.2, 0, x);
    uint32_t i1, i2;
    idra_kmeans_outcome o1, o2;
    assert_int_equal(idra_kmeans_update(&k1, x, &i1, &o1), IDRA_OK);
    assert_int_equal(idra_kmeans_update(&k2, x, &i2, &o2), IDRA_OK);
    assert_int_equal(i1, i2);
    assert_int_equal(o1, o2);
  }
  assert_memory_equal(k2.centroids, k1.centroids, 12 * 4 * sizeof(idra_s));
  assert_memory_equal(k2.sums, k1.sums, 12 * 4 * sizeof(idra_kmeans_sum));

  /* Corrupt states are refused and leave the clusterer alone. */
  uint32_t n = k1.count;
  memcpy(sums, k1.sums, sizeof sums);
  memcpy(counts, k1.counts, sizeof counts);
  assert_int_equal(idra_kmeans_restore(&k2, 13, sums, counts), IDRA_ECORRUPT);
  counts[1] = 0;
  assert_int_equal(idra_kmeans_restore(&k2, n, sums, counts), IDRA_ECORRUPT);
  counts[1] = 1;
  sums[4] = PER_BUILD((idra_kmeans_sum)2000 * 65536, 2000.0);
  assert_int_equal(idra_kmeans_restore(&k2, n, sums, counts), IDRA_ECORRUPT);
  assert_int_equal(idra_kmeans_restore(&k2, n, NULL, counts), IDRA_EINVAL);
  assert_memory_equal(k2.centroids, k1.centroids, 12 * 4 * sizeof(idra_s));
  assert_int_equal(k2.count, n);
  assert_int_equal(idra_kmeans_restore(&k2, 0, NULL, NULL), IDRA_OK);
  assert_int_equal(k2.count, 0);
  idra_kmeans_clear(&k1);
  assert_int_equal(k1.count, 0);
  assert_int_equal(k1.counts[0], 0);
  assert_true(k1.centroids[0] == 0);
}

static void bad_parameters_and_small_arenas_are_refused(void **state) {
  (void)state;
  idra_kmeans km;
  idra_arena a;
  idra_kmeans_params good = idra_kmeans_default_params(8, 16), bad[8];
  for (int i = 0; i < 8; i++) bad[i] = good;
  bad[0].dim = 0;
  bad[1].dim = IDRA_KMEANS_MAX_DIM + 1;
  bad[2].max_clusters = 0;
  bad[3].max_clusters = IDRA_KMEANS_MAX_CLUSTERS + 1;
  bad[4].threshold = 0;
  bad[5].min_centroid_distance = S(-0.1);
  bad[6].width = 0;
  bad[7].metric = (idra_kmeans_metric)5;
  assert_int_equal(idra_arena_init(&a, arena_buf, sizeof arena_buf), IDRA_OK);
  for (int i = 0; i < 8; i++) {
    assert_int_equal(idra_kmeans_bytes(&bad[i]), 0);
    assert_int_equal(idra_kmeans_init(&km, &bad[i], &a), IDRA_EINVAL);
  }
  bad[0] = good;
  bad[0].activation = (idra_kmeans_activation_kind)9;
  assert_int_equal(idra_kmeans_init(&km, &bad[0], &a), IDRA_EINVAL);
  assert_int_equal(idra_kmeans_init(NULL, &good, &a), IDRA_EINVAL);
  assert_int_equal(idra_kmeans_init(&km, NULL, &a), IDRA_EINVAL);
  size_t need = idra_kmeans_bytes(&good);
  assert_true(need >= 16 * 8 * (sizeof(idra_s) + sizeof(idra_kmeans_sum)) + 16 * 4);
  assert_int_equal(idra_arena_init(&a, arena_buf, 16 * 8 * sizeof(idra_s)), IDRA_OK);
  assert_int_equal(idra_kmeans_init(&km, &good, &a), IDRA_ENOMEM);
  assert_int_equal(a.used, 0); /* a failed init gives its memory back */
  assert_int_equal(idra_arena_init(&a, arena_buf + 3, need), IDRA_OK);
  assert_int_equal(idra_kmeans_init(&km, &good, &a), IDRA_OK);
  idra_s x[8] = {0};
  assert_int_equal(idra_kmeans_update(NULL, x, NULL, NULL), IDRA_EINVAL);
  assert_int_equal(idra_kmeans_update(&km, NULL, NULL, NULL), IDRA_EINVAL);
  assert_int_equal(idra_kmeans_nearest(&km, NULL, NULL, NULL), IDRA_EINVAL);
#if !IDRA_SCALAR_FIXED
  x[3] = NAN;
  assert_int_equal(idra_kmeans_update(&km, x, NULL, NULL), IDRA_ERANGE);
  x[3] = INFINITY;
  assert_int_equal(idra_kmeans_update(&km, x, NULL, NULL), IDRA_ERANGE);
  assert_int_equal(km.count, 0);
#endif
}

/* ---- batch --------------------------------------------------------------- */

/* Naive Lloyd from the given initial points, with the rules of
 * idra/kmeans.h: ties keep a point's cluster, else go to the lowest index;
 * an empty cluster takes the farthest point of a cluster of >= 2. */
typedef struct ref_batch {
  uint32_t labels[MAXN], counts[MAXK], iterations, reseeded;
  idra_s cent[MAXK * MAXD];
  double inertia, margin;
  int converged;
} ref_batch;

static void ref_lloyd(const idra_s *pts, uint32_t n, uint32_t dim, uint32_t k, const uint32_t *chosen,
                      uint32_t max_iter, ref_batch *rb) {
  static double sums[MAXK * MAXD], dist[MAXN];
  memset(rb, 0, sizeof *rb);
  rb->margin = 1;
  for (uint32_t c = 0; c < k; c++) memcpy(rb->cent + c * dim, pts + chosen[c] * dim, dim * sizeof(idra_s));
  for (uint32_t i = 0; i < n; i++) rb->labels[i] = UINT32_MAX;
  for (uint32_t it = 1; it <= max_iter; it++) {
    uint32_t changed = 0;
    memset(sums, 0, sizeof sums);
    memset(rb->counts, 0, sizeof rb->counts);
    rb->inertia = 0;
    for (uint32_t i = 0; i < n; i++) {
      double dc[MAXK], best = 1e300;
      for (uint32_t c = 0; c < k; c++) {
        dc[c] = ref_d2(pts + i * dim, rb->cent + c * dim, dim);
        best = fmin(best, dc[c]);
      }
      uint32_t pick = UINT32_MAX;
      if (rb->labels[i] != UINT32_MAX && dc[rb->labels[i]] == best) pick = rb->labels[i];
      for (uint32_t c = 0; c < k && pick == UINT32_MAX; c++)
        if (dc[c] == best) pick = c;
      for (uint32_t c = 0; c < k; c++)
        if (dc[c] != best) rb->margin = fmin(rb->margin, (dc[c] - best) / (dc[c] + best));
      if (pick != rb->labels[i]) changed++;
      rb->labels[i] = pick;
      dist[i] = best;
      rb->inertia += best;
      rb->counts[pick]++;
      for (uint32_t j = 0; j < dim; j++) sums[pick * dim + j] += D(pts[i * dim + j]);
    }
    rb->iterations = it;
    if (!changed) {
      rb->converged = 1;
      return;
    }
    for (uint32_t c = 0; c < k; c++) {
      if (rb->counts[c]) continue;
      uint32_t far = UINT32_MAX;
      for (uint32_t i = 0; i < n; i++)
        if (rb->counts[rb->labels[i]] >= 2 && (far == UINT32_MAX || dist[i] > dist[far])) far = i;
      uint32_t from = rb->labels[far];
      for (uint32_t j = 0; j < dim; j++) {
        sums[from * dim + j] -= D(pts[far * dim + j]);
        sums[c * dim + j] += D(pts[far * dim + j]);
      }
      rb->counts[from]--;
      rb->counts[c] = 1;
      rb->labels[far] = c;
      dist[far] = 0;
      rb->reseeded++;
    }
    for (uint32_t c = 0; c < k; c++)
      for (uint32_t j = 0; j < dim; j++) rb->cent[c * dim + j] = S(sums[c * dim + j] / rb->counts[c]);
  }
}

static void blob_points(uint64_t seed, uint32_t n, uint32_t dim, uint32_t hidden, double scale, double noise,
                        idra_s *pts) {
  idra_rng r;
  idra_rng_seed(&r, seed, 99);
  double centres[32 * MAXD];
  random_centres(&r, centres, hidden, dim, scale);
  for (uint32_t i = 0; i < n; i++) blob_point(&r, centres, hidden, dim, noise, 0, pts + i * dim);
}

/* Batch-clusters pts with km and compares with ref_lloyd from the same init. */
static void batch_against_reference(const idra_s *pts, uint32_t n, uint32_t dim, uint32_t k, uint32_t max_iter,
                                    uint64_t seed, const uint32_t *start, ref_batch *rb) {
  static uint32_t labels[MAXN];
  idra_kmeans_params p = idra_kmeans_default_params(dim, k + 3);
  idra_kmeans km;
  idra_arena a, ws;
  init_km(&km, &p, &a);
  size_t need = idra_kmeans_batch_bytes(&p, n, k);
  assert_true(need > 0 && need <= sizeof work_buf);
  assert_int_equal(idra_arena_init(&ws, work_buf + 1, need), IDRA_OK);
  idra_rng r, r_copy;
  idra_rng_seed(&r, seed, 5);
  r_copy = r;
  uint32_t chosen[MAXK];
  if (start) {
    memcpy(chosen, start, k * sizeof(uint32_t));
  } else {
    assert_int_equal(idra_kmeans_plusplus(pts, n, dim, k, &r_copy, &ws, chosen), IDRA_OK);
    assert_int_equal(ws.used, 0); /* scratch released */
  }
  idra_kmeans_batch_params bp = {k, max_iter, start};
  idra_kmeans_batch_report rep;
  labels[n - 1] = 12345;
  int st = idra_kmeans_batch(&km, pts, n, &bp, &r, &ws, labels, &rep);
  assert_int_equal(ws.used, 0);
  assert_memory_equal(&r, &r_copy, sizeof r); /* the same draws as the seeding alone */
  ref_lloyd(pts, n, dim, k, chosen, max_iter, rb);
  if (!(rb->margin > PER_BUILD(0, 1e-5))) fail_msg("data too close to a tie: margin %.3g", rb->margin);
  assert_int_equal(st, rb->converged ? IDRA_OK : IDRA_ENOCONV);
  assert_int_equal(rep.converged, rb->converged);
  assert_int_equal(rep.iterations, rb->iterations);
  assert_int_equal(rep.reseeded, rb->reseeded);
  assert_close(idra_acc_to_double(rep.inertia), rb->inertia, PER_BUILD(1e-9, 1e-5 * rb->inertia));
  assert_int_equal(km.count, k);
  assert_memory_equal(labels, rb->labels, n * sizeof(uint32_t));
  for (uint32_t c = 0; c < k; c++) {
    assert_int_equal(km.counts[c], rb->counts[c]);
    assert_true(km.counts[c] >= 1);
    for (uint32_t j = 0; j < dim; j++) assert_close(D(km.centroids[c * dim + j]), D(rb->cent[c * dim + j]), PER_BUILD(0, 1e-6));
  }
  for (uint32_t c = k; c < k + 3; c++) assert_int_equal(km.counts[c], 0);
}

static void batch_matches_naive_lloyd(void **state) {
  (void)state;
  static idra_s pts[MAXN * MAXD];
  static ref_batch rb;
  /* Small and odd: 300 points in 3-D, 7 clusters. */
  blob_points(1, 300, 3, 9, 1.0, 0.3, pts);
  batch_against_reference(pts, 300, 3, 7, 100, 11, NULL, &rb);
  assert_int_equal(rb.converged, 1);
  /* The thesis's motor clusters: 2,000 samples of 6 joints -> 100 clusters. */
  blob_points(2, 2000, 6, 20, 2.0, 0.25, pts);
  batch_against_reference(pts, 2000, 6, 100, 100, 12, NULL, &rb);
  /* An iteration limit that stops it early: IDRA_ENOCONV, still the means. */
  batch_against_reference(pts, 2000, 6, 100, 2, 12, NULL, &rb);
  assert_int_equal(rb.converged, 0);
}

static void batch_reseeds_empty_clusters(void **state) {
  (void)state;
  /* Three distinct points, five copies each, five clusters: k-means++ must
   * take duplicates, two clusters come out empty and are re-seeded. */
  static idra_s pts[15 * 2];
  const double where[3][2] = {{0, 0}, {1, 0}, {0, 1}};
  for (int i = 0; i < 15; i++) {
    pts[2 * i] = S(where[i % 3][0]);
    pts[2 * i + 1] = S(where[i % 3][1]);
  }
  static ref_batch rb;
  batch_against_reference(pts, 15, 2, 5, 50, 3, NULL, &rb);
  assert_int_equal(rb.converged, 1);
  assert_true(rb.reseeded >= 1);
  /* Distinct points from a given start: cluster 2 loses all its points
   * when the means move, and takes the farthest point of another cluster. */
  const double grid[7][2] = {{0.5, 0.25}, {1.25, 0.5}, {0.75, 0.25}, {0.25, 1.5}, {0.5, 0}, {1, 2}, {0.5, 1.75}};
  idra_s spread[14];
  for (int i = 0; i < 7; i++) {
    spread[2 * i] = S(grid[i][0]);
    spread[2 * i + 1] = S(grid[i][1]);
  }
  const uint32_t start[3] = {0, 1, 2};
  batch_against_reference(spread, 7, 2, 3, 100, 0, start, &rb);
  assert_int_equal(rb.converged, 1);
  assert_int_equal(rb.reseeded, 1);
}

static void plusplus_weights_by_squared_distance(void **state) {
  (void)state;
  /* 1-D points 0, 1, 3: after the first pick, the second is drawn with
   * probability proportional to D^2. */
  const idra_s pts[3] = {0, S(1), S(3)};
  const double want[3][3] = {{0, 0.1, 0.9}, {0.2, 0, 0.8}, {9.0 / 13, 4.0 / 13, 0}};
  uint32_t hits[3][3] = {{0}}, firsts[3] = {0};
  idra_arena ws;
  for (uint64_t seed = 0; seed < 3000; seed++) {
    idra_rng r;
    idra_rng_seed(&r, seed, 1);
    uint32_t chosen[2];
    assert_int_equal(idra_arena_init(&ws, work_buf, 4096), IDRA_OK);
    assert_int_equal(idra_kmeans_plusplus(pts, 3, 1, 2, &r, &ws, chosen), IDRA_OK);
    assert_true(chosen[0] != chosen[1]);
    firsts[chosen[0]]++;
    hits[chosen[0]][chosen[1]]++;
  }
  for (int f = 0; f < 3; f++) {
    assert_close(firsts[f] / 3000.0, 1.0 / 3, 0.04);
    for (int s = 0; s < 3; s++) assert_close((double)hits[f][s] / firsts[f], want[f][s], 0.04);
  }
  /* Same seed, same picks; all points equal: the lowest unchosen indices. */
  idra_s same[6] = {S(2), S(2), S(2), S(2), S(2), S(2)};
  idra_rng r;
  idra_rng_seed(&r, 5, 5);
  uint32_t c1[4], c2[4];
  assert_int_equal(idra_arena_init(&ws, work_buf, 4096), IDRA_OK);
  assert_int_equal(idra_kmeans_plusplus(same, 6, 1, 4, &r, &ws, c1), IDRA_OK);
  for (int i = 1; i < 4; i++) assert_int_equal(c1[i], (uint32_t)(i - 1) + (c1[0] <= (uint32_t)(i - 1) ? 1 : 0));
  static idra_s pts2[MAXN * MAXD];
  blob_points(7, 500, 4, 6, 1.0, 0.2, pts2);
  assert_int_equal(idra_arena_init(&ws, work_buf, sizeof work_buf), IDRA_OK);
  idra_rng_seed(&r, 9, 9);
  assert_int_equal(idra_kmeans_plusplus(pts2, 500, 4, 4, &r, &ws, c1), IDRA_OK);
  idra_rng_seed(&r, 9, 9);
  assert_int_equal(idra_kmeans_plusplus(pts2, 500, 4, 4, &r, &ws, c2), IDRA_OK);
  assert_memory_equal(c1, c2, sizeof c1);
}

static void batch_errors(void **state) {
  (void)state;
  static idra_s pts[100 * 2];
  blob_points(3, 100, 2, 4, 1.0, 0.2, pts);
  idra_kmeans_params p = idra_kmeans_default_params(2, 8);
  idra_kmeans km;
  idra_arena a, ws;
  init_km(&km, &p, &a);
  assert_int_equal(idra_kmeans_update(&km, pts, NULL, NULL), IDRA_OK);
  idra_rng r;
  idra_rng_seed(&r, 1, 1);
  idra_kmeans_batch_params bp = {4, 50, NULL};
  assert_int_equal(idra_arena_init(&ws, work_buf, sizeof work_buf), IDRA_OK);
  const uint32_t far_start[4] = {0, 1, 2, 100};
  const idra_kmeans_batch_params bad[] = {{0, 50, NULL}, {9, 50, NULL}, {4, 0, NULL}, {4, 50, far_start}};
  for (int i = 0; i < 4; i++)
    assert_int_equal(idra_kmeans_batch(&km, pts, 100, &bad[i], &r, &ws, NULL, NULL), IDRA_EINVAL);
  assert_int_equal(idra_kmeans_batch(&km, pts, 3, &bp, &r, &ws, NULL, NULL), IDRA_EINVAL); /* k > n */
  assert_int_equal(idra_kmeans_batch(&km, NULL, 100, &bp, &r, &ws, NULL, NULL), IDRA_EINVAL);
  assert_int_equal(idra_kmeans_batch(&km, pts, 100, &bp, NULL, &ws, NULL, NULL), IDRA_EINVAL); /* no rng, no start */
  assert_int_equal(idra_kmeans_batch_bytes(&p, 0, 4), 0);
  assert_int_equal(idra_kmeans_plusplus(pts, 100, 2, 101, &r, &ws, (uint32_t[4]){0}), IDRA_EINVAL);
  size_t need = idra_kmeans_batch_bytes(&p, 100, 4);
  assert_int_equal(idra_arena_init(&ws, work_buf, need / 2), IDRA_OK);
  assert_int_equal(idra_kmeans_batch(&km, pts, 100, &bp, &r, &ws, NULL, NULL), IDRA_ENOMEM);
  assert_int_equal(idra_kmeans_plusplus(pts, 100, 2, 4, &r, &ws, (uint32_t[4]){0}), IDRA_ENOMEM);
  assert_int_equal(km.count, 1); /* unchanged */
#if !IDRA_SCALAR_FIXED
  assert_int_equal(idra_arena_init(&ws, work_buf, need), IDRA_OK);
  pts[17] = NAN;
  assert_int_equal(idra_kmeans_batch(&km, pts, 100, &bp, &r, &ws, NULL, NULL), IDRA_ERANGE);
  assert_int_equal(idra_kmeans_plusplus(pts, 100, 2, 4, &r, &ws, (uint32_t[4]){0}), IDRA_ERANGE);
  assert_int_equal(km.count, 1);
#endif
  /* After a batch run the clusterer answers queries and carries on online. */
  blob_points(3, 100, 2, 4, 1.0, 0.2, pts);
  assert_int_equal(idra_arena_init(&ws, work_buf, need), IDRA_OK);
  idra_kmeans_batch_report rep;
  assert_int_equal(idra_kmeans_batch(&km, pts, 100, &bp, &r, &ws, NULL, &rep), IDRA_OK);
  assert_int_equal(km.count, 4);
  uint32_t total = 0;
  for (int c = 0; c < 4; c++) total += km.counts[c];
  assert_int_equal(total, 100);
  idra_kmeans_outcome what;
  assert_int_equal(idra_kmeans_update(&km, pts, NULL, &what), IDRA_OK);
  assert_int_equal(what, IDRA_KMEANS_JOINED);
}

int main(void) {
  const struct CMUnitTest tests[] = {
    cmocka_unit_test(online_streams_match_reference),
    cmocka_unit_test(min_centroid_distance_is_never_violated),
    cmocka_unit_test(threshold_is_strict_and_joins_average),
    cmocka_unit_test(full_set_of_clusters_only_assigns),
    cmocka_unit_test(full_cluster_stops_moving_but_answers),
    cmocka_unit_test(min_distance_refuses_foundings_and_joins),
    cmocka_unit_test(rms_metric_is_per_element),
    cmocka_unit_test(distances_nearest_and_activations),
    cmocka_unit_test(activation_functions_and_ties),
    cmocka_unit_test(out_of_range_elements_are_clamped),
    cmocka_unit_test(state_restores_and_carries_on),
    cmocka_unit_test(bad_parameters_and_small_arenas_are_refused),
    cmocka_unit_test(batch_matches_naive_lloyd),
    cmocka_unit_test(batch_reseeds_empty_clusters),
    cmocka_unit_test(plusplus_weights_by_squared_distance),
    cmocka_unit_test(batch_errors),
  };
  return cmocka_run_group_tests_name("kmeans_" IDRA_SCALAR_NAME, tests, NULL, NULL);
}
