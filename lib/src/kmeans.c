#include "idra/kmeans.h"

#include <string.h>

#include "idra/vec.h"

#if IDRA_SCALAR_FIXED
_Static_assert(IDRA_KMEANS_MAX_DIM <= 1024, "squared distances of more than 1024 elements may leave 64 bits");
/* A squared distance: Q32.32 in 64 unsigned bits. Every element difference
 * is below 2^27 LSB (inputs clamped to IDRA_KMEANS_RANGE), so its square is
 * below 2^54 and a sum of up to 1024 of them stays below 2^64: exact. */
typedef uint64_t km_d2;
#define KM_D2_MAX UINT64_MAX
#else
typedef double km_d2;
#define KM_D2_MAX 1e300
#endif

/* Elements a clamped distance copies at a time (stack use of the slow path). */
#define KM_CHUNK 64u

static inline idra_s clamp_in(idra_s v) {
#if !IDRA_SCALAR_FIXED
  if (!(v == v)) return 0; /* NaN counts as 0 in queries; updates refuse it */
#endif
  return idra_clamp(v, -IDRA_KMEANS_RANGE, IDRA_KMEANS_RANGE);
}

/* 1 if every element lies within +-IDRA_KMEANS_RANGE (0 for NaN). */
static int in_range(const idra_s *x, size_t n) {
  for (size_t j = 0; j < n; j++)
    if (!(idra_abs(x[j]) <= IDRA_KMEANS_RANGE)) return 0;
  return 1;
}

#if !IDRA_SCALAR_FIXED
static int all_finite(const idra_s *x, size_t n) {
  for (size_t j = 0; j < n; j++)
    if (!(x[j] - x[j] == 0.0f)) return 0; /* NaN and +-Inf give NaN */
  return 1;
}
#endif

#if IDRA_SCALAR_FIXED
/* (a - b)^2 of two in-range elements: the difference fits 32 bits (below
 * 2^27), so the square is one widening 32 x 32 multiply, which vectorises
 * where the target has one. */
static inline uint64_t square_diff(idra_s a, idra_s b) {
  int32_t d = a - b;
  return (uint64_t)((int64_t)d * d);
}
#endif

/* Squared Euclidean distance of two in-range vectors. */
static inline km_d2 d2_fast(const idra_s *a, const idra_s *b, uint32_t n) {
#if IDRA_SCALAR_FIXED
  /* |a - b| < 2^27, so (a - b)^2 < 2^54. The main loop runs a multiple of 8
   * times so that GCC's cheap vectoriser (-O2) takes it when the target has
   * a widening multiply (e.g. -march=native). */
  uint64_t s = 0;
  const uint32_t m = n & ~7u;
  for (uint32_t j = 0; j < m; j++) s += square_diff(a[j], b[j]);
  for (uint32_t j = m; j < n; j++) s += square_diff(a[j], b[j]);
  return s;
#else
  return idra_vec_dist2_acc(a, b, n); /* float lanes, summed in double */
#endif
}

/* The same for vectors that may leave the range: both are clamped, a chunk
 * at a time, then measured with the fast kernel (exact in the fixed build,
 * whatever the chunking). */
static km_d2 d2_clamped(const idra_s *a, const idra_s *b, uint32_t n) {
  idra_s ca[KM_CHUNK], cb[KM_CHUNK];
  km_d2 s = 0;
  for (uint32_t j0 = 0; j0 < n; j0 += KM_CHUNK) {
    uint32_t m = n - j0 < KM_CHUNK ? n - j0 : KM_CHUNK;
    for (uint32_t j = 0; j < m; j++) {
      ca[j] = clamp_in(a[j0 + j]);
      cb[j] = clamp_in(b[j0 + j]);
    }
    s += d2_fast(ca, cb, m);
  }
  return s;
}

/* Elements summed between two checks of the partial-distance search. It
 * pays off in scalar integer code (about 1.5x at -O2, and on a Cortex-M4).
 * Where the compiler has a vector widening multiply (SSE4.1's pmuldq, so
 * -march=native on x86-64) the whole vector in one vectorised piece is
 * faster: 128 x 32 updates went from 0.65x to 0.37x the naive double loop
 * on AVX2 (nearest_of then takes four centroids at a time). The float
 * build's vectorised kernel is faster in one piece too.
 * The sums are exact, so the result is the same either way. */
#if IDRA_SCALAR_FIXED && !defined(__SSE4_1__)
#define KM_BLOCK 16u
#else
#define KM_BLOCK IDRA_KMEANS_MAX_DIM
#endif

/* Squared distance of x to c, or any partial sum above bound once it is
 * clear the result would exceed bound (sums only grow). Always the same
 * summation order, so every caller sees the same value for the same pair. */
static inline km_d2 d2_bounded(const idra_s *x, const idra_s *c, uint32_t n, int fast, km_d2 bound) {
  if (!fast) return d2_clamped(x, c, n);
  km_d2 d = 0;
  uint32_t j = 0;
  for (; j + KM_BLOCK <= n; j += KM_BLOCK) {
    d += d2_fast(x + j, c + j, KM_BLOCK);
    if (d > bound) return d;
  }
  return d + d2_fast(x + j, c + j, n - j);
}

/* The full squared distance: the same value as d2_bounded with no bound (an
 * exact integer sum in the fixed build, one piece in the float build), by
 * one loop over the whole vector, which compilers vectorise more readily
 * than the blocks (GCC -O3 unrolls a 16-element block to scalar code). */
static inline km_d2 d2_of(const idra_s *a, const idra_s *b, uint32_t n, int fast) {
  return fast ? d2_fast(a, b, n) : d2_clamped(a, b, n);
}

/* A squared distance in the units of the metric (RMS divides by dim, rounded). */
static km_d2 metric2(const idra_kmeans_params *p, km_d2 d2) {
  if (p->metric == IDRA_KMEANS_EUCLIDEAN) return d2;
#if IDRA_SCALAR_FIXED
  return d2 / p->dim + (d2 % p->dim >= (p->dim + 1) / 2 ? 1u : 0u);
#else
  return d2 / (double)p->dim;
#endif
}

/* t^2 for a distance t in metric units, on the scale of km_d2. */
static km_d2 square(idra_s t) {
#if IDRA_SCALAR_FIXED
  uint64_t u = t < 0 ? 0u : (uint64_t)t;
  return u * u;
#else
  return (double)t * (double)t;
#endif
}

/* sqrt of a squared distance, as idra_s (saturating). */
static idra_s root(km_d2 m2) {
#if IDRA_SCALAR_FIXED
  return m2 > (uint64_t)INT64_MAX ? IDRA_S_MAX : idra_acc_sqrt((idra_acc)m2);
#else
  return (float)IDRA_SQRT(m2);
#endif
}

static inline idra_kmeans_sum sum_of(idra_s v) { return (idra_kmeans_sum)v; }

/* sum / n rounded to nearest (ties away from zero), n >= 1. */
static idra_s mean_of(idra_kmeans_sum s, uint32_t n) {
#if IDRA_SCALAR_FIXED
  uint64_t u = s >= 0 ? (uint64_t)s : 0u - (uint64_t)s;
  uint64_t q = (u + n / 2) / n;
  if (q > (uint64_t)INT32_MAX) q = (uint64_t)INT32_MAX;
  return s >= 0 ? (idra_s)q : -(idra_s)q;
#else
  return (float)(s / (double)n);
#endif
}

static int metric_valid(idra_kmeans_metric m) { return m == IDRA_KMEANS_EUCLIDEAN || m == IDRA_KMEANS_RMS; }
static int activation_valid(idra_kmeans_activation_kind a) {
  return a == IDRA_KMEANS_GAUSSIAN || a == IDRA_KMEANS_LINEAR;
}

static int params_valid(const idra_kmeans_params *p) {
  return p && p->dim >= 1 && p->dim <= IDRA_KMEANS_MAX_DIM && p->max_clusters >= 1 &&
         p->max_clusters <= IDRA_KMEANS_MAX_CLUSTERS && metric_valid(p->metric) && p->threshold > 0 &&
         p->min_centroid_distance >= 0 && activation_valid(p->activation) && p->width > 0;
}

idra_kmeans_params idra_kmeans_default_params(uint32_t dim, uint32_t max_clusters) {
  idra_kmeans_params p = {dim, max_clusters, 0, IDRA_KMEANS_EUCLIDEAN, IDRA_C(0.3), 0, IDRA_KMEANS_GAUSSIAN,
                          IDRA_C(0.5)};
  return p;
}

/* Adds the arena bytes of count elements of size bytes each. */
static int add_array(size_t *total, size_t count, size_t size) {
  size_t bytes;
  if (idra_size_mul(&bytes, count, size) != IDRA_OK) return IDRA_ERANGE;
  return idra_arena_size_add(total, bytes, 0);
}

size_t idra_kmeans_bytes(const idra_kmeans_params *params) {
  if (!params_valid(params)) return 0;
  size_t rows, total = 0;
  if (idra_size_mul(&rows, params->max_clusters, params->dim) != IDRA_OK) return 0;
  if (add_array(&total, rows, sizeof(idra_s)) || add_array(&total, rows, sizeof(idra_kmeans_sum)) ||
      add_array(&total, params->max_clusters, sizeof(uint32_t)) || add_array(&total, params->dim, sizeof(idra_s)))
    return 0;
  return total;
}

int idra_kmeans_init(idra_kmeans *km, const idra_kmeans_params *params, idra_arena *arena) {
  if (!km || !arena || !params_valid(params) || idra_kmeans_bytes(params) == 0) return IDRA_EINVAL;
  size_t rows = (size_t)params->max_clusters * params->dim; /* checked by idra_kmeans_bytes */
  idra_arena_mark_t mark = idra_arena_mark(arena);
  idra_s *centroids = idra_arena_zalloc(arena, rows * sizeof(idra_s), 0);
  idra_kmeans_sum *sums = idra_arena_zalloc(arena, rows * sizeof(idra_kmeans_sum), 0);
  uint32_t *counts = idra_arena_zalloc(arena, params->max_clusters * sizeof(uint32_t), 0);
  idra_s *scratch = idra_arena_zalloc(arena, params->dim * sizeof(idra_s), 0);
  if (!centroids || !sums || !counts || !scratch) {
    idra_arena_reset(arena, mark);
    return IDRA_ENOMEM;
  }
  km->params = *params;
  km->count = 0;
  km->centroids = centroids;
  km->sums = sums;
  km->counts = counts;
  km->scratch = scratch;
  return IDRA_OK;
}

void idra_kmeans_clear(idra_kmeans *km) {
  if (!km) return;
  size_t rows = (size_t)km->params.max_clusters * km->params.dim;
  memset(km->centroids, 0, rows * sizeof(idra_s));
  memset(km->sums, 0, rows * sizeof(idra_kmeans_sum));
  memset(km->counts, 0, km->params.max_clusters * sizeof(uint32_t));
  km->count = 0;
}

/* Nearest of the first n centroids by squared distance. Ties go to prefer
 * when it is among the nearest (batch: a point keeps its cluster), else to
 * the lowest index; prefer = UINT32_MAX for none. */
#if IDRA_SCALAR_FIXED && defined(__SSE4_1__)
/* Squared distances of x to the four consecutive in-range centroids at c:
 * four sums in one vectorised pass over x (the online update 128 x 32 went
 * from 0.6x to 0.44x the naive double loop on AVX2). */
static inline void d2_four(const idra_s *x, const idra_s *c, uint32_t dim, km_d2 d[4]) {
  uint64_t s0 = 0, s1 = 0, s2 = 0, s3 = 0;
  for (uint32_t j = 0; j < dim; j++) {
    s0 += square_diff(x[j], c[j]);
    s1 += square_diff(x[j], c[dim + j]);
    s2 += square_diff(x[j], c[2 * dim + j]);
    s3 += square_diff(x[j], c[3 * dim + j]);
  }
  d[0] = s0, d[1] = s1, d[2] = s2, d[3] = s3;
}
#endif

static uint32_t nearest_of(const idra_s *centroids, uint32_t n, uint32_t dim, const idra_s *x, int fast,
                           uint32_t prefer, km_d2 *best_d2) {
  uint32_t best = 0, i = 0;
  km_d2 bd = KM_D2_MAX;
#if IDRA_SCALAR_FIXED && defined(__SSE4_1__)
  /* Full distances four at a time, taken in index order by the same rule as
   * below: the same choice (the search below only skips losers early).
   * GCC 12 vectorises the four sums well only when it knows dim is small:
   * 0.96x the naive loop without the bound, 0.44x with it. */
  if (fast && dim <= 64)
    for (; i + 4 <= n; i += 4) {
      km_d2 d[4];
      d2_four(x, centroids + (size_t)i * dim, dim, d);
      for (uint32_t k = 0; k < 4; k++)
        if (d[k] < bd || (d[k] == bd && i + k == prefer)) {
          bd = d[k];
          best = i + k;
        }
    }
#endif
  for (; i < n; i++) {
    /* Partial distance search: a centroid is left as soon as its running
     * sum exceeds the best so far (the result is that of a full search). */
    km_d2 d = d2_bounded(x, centroids + (size_t)i * dim, dim, fast, bd);
    if (d < bd || (d == bd && i == prefer)) {
      bd = d;
      best = i;
    }
  }
  *best_d2 = bd;
  return best;
}

/* Writes the centroid cluster i would have after absorbing x into out. */
static void centroid_with(const idra_kmeans *km, uint32_t i, const idra_s *x, idra_s *out) {
  uint32_t dim = km->params.dim, n = km->counts[i] + 1;
  const idra_kmeans_sum *s = km->sums + (size_t)i * dim;
  for (uint32_t j = 0; j < dim; j++) out[j] = mean_of(s[j] + sum_of(clamp_in(x[j])), n);
}

/* A squared Euclidean distance beyond which metric2() is surely >= m2. */
static km_d2 d2_bound_for(const idra_kmeans_params *p, km_d2 m2) {
  if (p->metric == IDRA_KMEANS_EUCLIDEAN) return m2;
#if IDRA_SCALAR_FIXED
  return m2 < UINT64_MAX / p->dim - 1 ? (m2 + 1) * p->dim : KM_D2_MAX;
#else
  return m2 * p->dim;
#endif
}

/* 1 if a centroid at c (in range) would lie closer than min2 (squared,
 * metric units) to any cluster other than skip. */
static int too_close(const idra_kmeans *km, const idra_s *c, uint32_t skip, km_d2 min2) {
  const uint32_t dim = km->params.dim;
  const km_d2 bound = d2_bound_for(&km->params, min2);
  for (uint32_t i = 0; i < km->count; i++)
    if (i != skip && metric2(&km->params, d2_bounded(c, km->centroids + (size_t)i * dim, dim, 1, bound)) < min2)
      return 1;
  return 0;
}

static void found(idra_kmeans *km, const idra_s *x) {
  uint32_t dim = km->params.dim, i = km->count;
  for (uint32_t j = 0; j < dim; j++) {
    idra_s v = clamp_in(x[j]);
    km->centroids[(size_t)i * dim + j] = v;
    km->sums[(size_t)i * dim + j] = sum_of(v);
  }
  km->counts[i] = 1;
  km->count++;
}

int idra_kmeans_update(idra_kmeans *km, const idra_s *x, uint32_t *index, idra_kmeans_outcome *outcome) {
  if (!km || !x) return IDRA_EINVAL;
  const idra_kmeans_params *p = &km->params;
  const uint32_t dim = p->dim;
#if !IDRA_SCALAR_FIXED
  if (!all_finite(x, dim)) return IDRA_ERANGE;
#endif
  idra_kmeans_outcome what;
  uint32_t at;
  if (km->count == 0) {
    at = 0;
    what = IDRA_KMEANS_FOUNDED;
    found(km, x);
  } else {
    km_d2 d2;
    at = nearest_of(km->centroids, km->count, dim, x, in_range(x, dim), UINT32_MAX, &d2);
    km_d2 m2 = metric2(p, d2), min2 = square(p->min_centroid_distance);
    if (m2 < square(p->threshold)) {
      uint32_t n = km->counts[at];
      if ((p->max_points != 0 && n >= p->max_points) || n == UINT32_MAX) {
        what = IDRA_KMEANS_FULL;
      } else {
        centroid_with(km, at, x, km->scratch);
        if (min2 > 0 && too_close(km, km->scratch, at, min2)) {
          what = IDRA_KMEANS_TOO_CLOSE;
        } else {
          what = IDRA_KMEANS_JOINED;
          idra_kmeans_sum *s = km->sums + (size_t)at * dim;
          for (uint32_t j = 0; j < dim; j++) s[j] += sum_of(clamp_in(x[j]));
          memcpy(km->centroids + (size_t)at * dim, km->scratch, dim * sizeof(idra_s));
          km->counts[at] = n + 1;
        }
      }
    } else if (km->count == p->max_clusters) {
      what = IDRA_KMEANS_AT_CAPACITY;
    } else if (m2 < min2) {
      what = IDRA_KMEANS_TOO_CLOSE;
    } else {
      what = IDRA_KMEANS_FOUNDED;
      at = km->count;
      found(km, x);
    }
  }
  if (index) *index = at;
  if (outcome) *outcome = what;
  return IDRA_OK;
}

int idra_kmeans_nearest(const idra_kmeans *km, const idra_s *x, uint32_t *index, idra_s *distance) {
  if (!km || !x) return IDRA_EINVAL;
  if (km->count == 0) return IDRA_ESTATE;
  km_d2 d2;
  uint32_t at =
      nearest_of(km->centroids, km->count, km->params.dim, x, in_range(x, km->params.dim), UINT32_MAX, &d2);
  if (index) *index = at;
  if (distance) *distance = root(metric2(&km->params, d2));
  return IDRA_OK;
}

uint32_t idra_kmeans_distances(const idra_kmeans *km, const idra_s *x, idra_s *d) {
  const uint32_t dim = km->params.dim;
  int fast = in_range(x, dim);
  for (uint32_t i = 0; i < km->count; i++)
    d[i] = root(metric2(&km->params, d2_of(x, km->centroids + (size_t)i * dim, dim, fast)));
  return km->count;
}

/* exp(-m2 / (2 width^2)) from a squared distance m2 in metric units: no
 * square root, one rounding of the exponent. The divisor depends on the
 * width only, so it is prepared once per call of idra_kmeans_activations. */
typedef struct gauss_divisor {
#if IDRA_SCALAR_FIXED
  uint64_t w2;  /* width^2 on the scale of km_d2 */
  uint64_t den; /* w2 >> shift, below 2^44 */
  int shift;    /* m2 and w2 are shifted right by this much */
  int log2_den; /* den = 2^log2_den, or -1 when den is no power of two */
#else
  double two_w2; /* 2 width^2 */
#endif
} gauss_divisor;

static gauss_divisor gauss_prepare(idra_s width) {
  gauss_divisor g;
#if IDRA_SCALAR_FIXED
  g.w2 = square(width);
  g.shift = 0;
  while ((g.w2 >> g.shift) >= ((uint64_t)1 << 44)) g.shift++;
  g.den = g.w2 >> g.shift;
  g.log2_den = -1;
  if (g.den != 0 && (g.den & (g.den - 1)) == 0) {
    g.log2_den = 0;
    while (((uint64_t)1 << g.log2_den) != g.den) g.log2_den++;
  }
#else
  g.two_w2 = 2.0 * (double)width * (double)width;
#endif
  return g;
}

static idra_s gauss_of(const gauss_divisor *g, km_d2 m2) {
#if IDRA_SCALAR_FIXED
  if (m2 / 24 >= g->w2) return 0; /* exponent >= 12: below half an LSB */
  /* exponent in Q16.16 = m2 * 2^15 / w2, rounded; m2 * 2^15 (< 24 w2 2^15) fits
   * once both are shifted. A power-of-two divisor (a width such as 0.5)
   * gives the same quotient by a shift. */
  uint64_t num = (m2 >> g->shift) << 15, half = g->den / 2;
  uint64_t e = g->log2_den >= 0 ? (num + half) >> g->log2_den : (num + half) / g->den;
  return idra_exp(-(idra_s)e);
#else
  return expf((float)(-m2 / g->two_w2));
#endif
}

static idra_s activation_of(const idra_kmeans_params *p, const gauss_divisor *g, km_d2 m2) {
  if (p->activation == IDRA_KMEANS_GAUSSIAN) return gauss_of(g, m2);
  return idra_max(idra_sub(IDRA_ONE, idra_div(root(m2), p->width)), 0);
}

idra_s idra_kmeans_activation(const idra_kmeans_params *params, idra_s distance) {
  gauss_divisor g = gauss_prepare(params->width);
  return activation_of(params, &g, square(distance));
}

void idra_kmeans_activations(const idra_kmeans *km, const idra_s *x, idra_s *y) {
  const uint32_t dim = km->params.dim;
  int fast = in_range(x, dim);
  gauss_divisor g = gauss_prepare(km->params.width);
  for (uint32_t i = 0; i < km->count; i++)
    y[i] = activation_of(&km->params, &g,
                         metric2(&km->params, d2_of(x, km->centroids + (size_t)i * dim, dim, fast)));
  for (uint32_t i = km->count; i < km->params.max_clusters; i++) y[i] = 0;
}

int idra_kmeans_restore(idra_kmeans *km, uint32_t count, const idra_kmeans_sum *sums, const uint32_t *counts) {
  if (!km || (count > 0 && (!sums || !counts))) return IDRA_EINVAL;
  const uint32_t dim = km->params.dim;
  if (count > km->params.max_clusters) return IDRA_ECORRUPT;
  for (uint32_t i = 0; i < count; i++) {
    if (counts[i] == 0) return IDRA_ECORRUPT;
    for (uint32_t j = 0; j < dim; j++) {
      idra_kmeans_sum s = sums[(size_t)i * dim + j];
#if IDRA_SCALAR_FIXED
      /* |mean| <= RANGE without forming the (possibly huge) quotient. */
      uint64_t u = s >= 0 ? (uint64_t)s : 0u - (uint64_t)s;
      if (u / counts[i] > (uint64_t)IDRA_KMEANS_RANGE) return IDRA_ECORRUPT;
#else
      double m = s / (double)counts[i];
      if (!(m >= -(double)IDRA_KMEANS_RANGE && m <= (double)IDRA_KMEANS_RANGE)) return IDRA_ECORRUPT;
#endif
    }
  }
  if (sums == km->sums && counts == km->counts) {
    /* in place (a loader decoded into km's own arrays): clear the rest only */
    size_t cap = km->params.max_clusters;
    memset(km->sums + (size_t)count * dim, 0, (cap - count) * dim * sizeof(idra_kmeans_sum));
    memset(km->counts + count, 0, (cap - count) * sizeof(uint32_t));
    memset(km->centroids, 0, cap * dim * sizeof(idra_s));
    km->count = 0;
  } else {
    idra_kmeans_clear(km);
    if (count == 0) return IDRA_OK;
    memcpy(km->sums, sums, (size_t)count * dim * sizeof(idra_kmeans_sum));
    memcpy(km->counts, counts, count * sizeof(uint32_t));
  }
  for (size_t e = 0; e < (size_t)count * dim; e++)
    km->centroids[e] = idra_clamp(mean_of(sums[e], counts[e / dim]), -IDRA_KMEANS_RANGE, IDRA_KMEANS_RANGE);
  km->count = count;
  return IDRA_OK;
}

/* ---- batch mode ---------------------------------------------------------- */

size_t idra_kmeans_batch_bytes(const idra_kmeans_params *params, uint32_t n_points, uint32_t k) {
  if (!params_valid(params) || n_points == 0 || k == 0) return 0;
  size_t total = 0;
  if (add_array(&total, n_points, sizeof(uint32_t)) || add_array(&total, n_points, sizeof(km_d2)) ||
      add_array(&total, k, sizeof(uint32_t)))
    return 0;
  return total;
}

#if IDRA_SCALAR_FIXED
/* The high 64 bits of a * b (portable, integer only). */
static uint64_t mulhi64(uint64_t a, uint64_t b) {
  uint64_t a0 = (uint32_t)a, a1 = a >> 32, b0 = (uint32_t)b, b1 = b >> 32;
  uint64_t p00 = a0 * b0, p01 = a0 * b1, p10 = a1 * b0, p11 = a1 * b1;
  uint64_t mid = (p00 >> 32) + (uint32_t)p01 + (uint32_t)p10;
  return p11 + (p01 >> 32) + (p10 >> 32) + (mid >> 32);
}
#endif

/* The D^2 draw of k-means++: an index with probability proportional to
 * weight[i] among unchosen points, or the lowest unchosen one if all weights
 * are 0. Two 32-bit draws per call in both builds. */
static uint32_t draw_weighted(const km_d2 *weight, const uint32_t *chosen_mark, uint32_t n, idra_rng *rng) {
  uint64_t u = (uint64_t)idra_rng_u32(rng) << 32;
  u |= idra_rng_u32(rng);
  uint32_t first_free = n, last_positive = n;
#if IDRA_SCALAR_FIXED
  /* Shift the weights so that their sum fits in 63 bits. */
  uint64_t max = 0;
  for (uint32_t i = 0; i < n; i++)
    if (!chosen_mark[i] && weight[i] > max) max = weight[i];
  int shift = 0, bits_max = 0, bits_n = 0;
  while (bits_max < 64 && (max >> bits_max) != 0) bits_max++;
  while (bits_n < 32 && ((uint64_t)n >> bits_n) != 0) bits_n++;
  if (bits_max + bits_n > 63) shift = bits_max + bits_n - 63;
  uint64_t total = 0;
  for (uint32_t i = 0; i < n; i++)
    if (!chosen_mark[i]) total += weight[i] >> shift;
  uint64_t r = mulhi64(u, total), acc = 0;
  for (uint32_t i = 0; i < n; i++) {
    if (chosen_mark[i]) continue;
    if (first_free == n) first_free = i;
    uint64_t w = weight[i] >> shift;
    if (w == 0) continue;
    last_positive = i;
    acc += w;
    if (r < acc) return i;
  }
#else
  double total = 0;
  for (uint32_t i = 0; i < n; i++)
    if (!chosen_mark[i]) total += weight[i];
  double r = (double)(u >> 11) * (1.0 / 9007199254740992.0) * total, acc = 0;
  for (uint32_t i = 0; i < n; i++) {
    if (chosen_mark[i]) continue;
    if (first_free == n) first_free = i;
    if (!(weight[i] > 0)) continue;
    last_positive = i;
    acc += weight[i];
    if (r < acc) return i;
  }
#endif
  return last_positive != n ? last_positive : first_free; /* rounding at the end / all weights 0 */
}

/* k-means++ over scratch arrays: mark[n] (0/1), dmin[n]. */
static void plusplus(const idra_s *points, uint32_t n, uint32_t dim, uint32_t k, int fast, idra_rng *rng,
                     uint32_t *mark, km_d2 *dmin, uint32_t *chosen) {
  for (uint32_t i = 0; i < n; i++) {
    mark[i] = 0;
    dmin[i] = KM_D2_MAX;
  }
  uint32_t pick = idra_rng_below(rng, n);
  for (uint32_t c = 0;; c++) {
    chosen[c] = pick;
    mark[pick] = 1;
    if (c + 1 == k) break;
    const idra_s *q = points + (size_t)pick * dim;
    for (uint32_t i = 0; i < n; i++) {
      km_d2 d = d2_of(points + (size_t)i * dim, q, dim, fast);
      if (d < dmin[i]) dmin[i] = d;
    }
    pick = draw_weighted(dmin, mark, n, rng);
  }
}

/* 1 if the n x dim points are all within range; refuses NaN/Inf (float). */
static int points_check(const idra_s *points, uint32_t n, uint32_t dim, int *fast) {
#if !IDRA_SCALAR_FIXED
  if (!all_finite(points, (size_t)n * dim)) return IDRA_ERANGE;
#endif
  *fast = in_range(points, (size_t)n * dim);
  return IDRA_OK;
}

int idra_kmeans_plusplus(const idra_s *points, uint32_t n_points, uint32_t dim, uint32_t k, idra_rng *rng,
                         idra_arena *workspace, uint32_t *chosen) {
  if (!points || !rng || !workspace || !chosen || dim == 0 || dim > IDRA_KMEANS_MAX_DIM || k == 0 ||
      n_points == 0 || k > n_points || (uint64_t)n_points * dim > SIZE_MAX / sizeof(km_d2))
    return IDRA_EINVAL;
  int fast, st = points_check(points, n_points, dim, &fast);
  if (st != IDRA_OK) return st;
  idra_arena_mark_t m = idra_arena_mark(workspace);
  uint32_t *mark = idra_arena_alloc(workspace, (size_t)n_points * sizeof(uint32_t), 0);
  km_d2 *dmin = idra_arena_alloc(workspace, (size_t)n_points * sizeof(km_d2), 0);
  if (!mark || !dmin) {
    idra_arena_reset(workspace, m);
    return IDRA_ENOMEM;
  }
  plusplus(points, n_points, dim, k, fast, rng, mark, dmin, chosen);
  idra_arena_reset(workspace, m);
  return IDRA_OK;
}

/* Moves point p (label from -> to) between the cluster sums of km. */
static void move_point(idra_kmeans *km, const idra_s *x, uint32_t from, uint32_t to) {
  uint32_t dim = km->params.dim;
  idra_kmeans_sum *sf = km->sums + (size_t)from * dim, *st = km->sums + (size_t)to * dim;
  for (uint32_t j = 0; j < dim; j++) {
    idra_kmeans_sum v = sum_of(clamp_in(x[j]));
    sf[j] -= v;
    st[j] += v;
  }
  km->counts[from]--;
  km->counts[to]++;
}

/* Re-seeds every empty cluster with the point farthest from its centroid
 * among clusters of >= 2 points (ties: lowest index). Returns how many. */
static uint32_t reseed_empty(idra_kmeans *km, const idra_s *points, uint32_t n, uint32_t *labels, km_d2 *dmin) {
  uint32_t done = 0, dim = km->params.dim;
  for (uint32_t c = 0; c < km->count; c++) {
    if (km->counts[c] != 0) continue;
    uint32_t far = n;
    for (uint32_t i = 0; i < n; i++)
      if (km->counts[labels[i]] >= 2 && (far == n || dmin[i] > dmin[far])) far = i;
    if (far == n) break; /* cannot happen while n >= k */
    move_point(km, points + (size_t)far * dim, labels[far], c);
    labels[far] = c;
    dmin[far] = 0;
    done++;
  }
  return done;
}

int idra_kmeans_batch(idra_kmeans *km, const idra_s *points, uint32_t n_points,
                      const idra_kmeans_batch_params *bp, idra_rng *rng, idra_arena *workspace, uint32_t *labels_out,
                      idra_kmeans_batch_report *report) {
  if (!km || !points || !bp || (!rng && !bp->start) || !workspace || n_points == 0 || bp->k == 0 || bp->k > n_points ||
      bp->k > km->params.max_clusters || bp->max_iter == 0 ||
      (uint64_t)n_points * km->params.dim > SIZE_MAX / sizeof(km_d2))
    return IDRA_EINVAL;
  if (bp->start)
    for (uint32_t c = 0; c < bp->k; c++)
      if (bp->start[c] >= n_points) return IDRA_EINVAL;
  const uint32_t dim = km->params.dim, k = bp->k, n = n_points;
  if (idra_kmeans_batch_bytes(&km->params, n, k) == 0) return IDRA_EINVAL;
  int fast, st = points_check(points, n, dim, &fast);
  if (st != IDRA_OK) return st;
  idra_arena_mark_t m = idra_arena_mark(workspace);
  uint32_t *labels = idra_arena_alloc(workspace, (size_t)n * sizeof(uint32_t), 0);
  km_d2 *dmin = idra_arena_alloc(workspace, (size_t)n * sizeof(km_d2), 0);
  uint32_t *chosen = idra_arena_alloc(workspace, (size_t)k * sizeof(uint32_t), 0);
  if (!labels || !dmin || !chosen) {
    idra_arena_reset(workspace, m);
    return IDRA_ENOMEM;
  }

  if (bp->start)
    memcpy(chosen, bp->start, (size_t)k * sizeof(uint32_t));
  else
    plusplus(points, n, dim, k, fast, rng, labels, dmin, chosen);
  idra_kmeans_clear(km);
  km->count = k;
  for (uint32_t c = 0; c < k; c++)
    for (uint32_t j = 0; j < dim; j++)
      km->centroids[(size_t)c * dim + j] = clamp_in(points[(size_t)chosen[c] * dim + j]);
  for (uint32_t i = 0; i < n; i++) labels[i] = UINT32_MAX;

  idra_kmeans_batch_report rep = {0, 0, 0, 0};
  const size_t row_elems = (size_t)k * dim;
  while (rep.iterations < bp->max_iter) {
    uint32_t changed = 0;
    memset(km->sums, 0, row_elems * sizeof(idra_kmeans_sum));
    memset(km->counts, 0, k * sizeof(uint32_t));
    idra_acc inertia = 0;
    for (uint32_t i = 0; i < n; i++) {
      const idra_s *x = points + (size_t)i * dim;
      km_d2 d2;
      uint32_t c = nearest_of(km->centroids, k, dim, x, fast, labels[i], &d2);
      if (c != labels[i]) changed++;
      labels[i] = c;
      dmin[i] = d2;
      idra_kmeans_sum *s = km->sums + (size_t)c * dim;
      for (uint32_t j = 0; j < dim; j++) s[j] += sum_of(clamp_in(x[j]));
      km->counts[c]++;
#if IDRA_SCALAR_FIXED
      inertia = d2 > (uint64_t)(INT64_MAX - inertia) ? INT64_MAX : inertia + (int64_t)d2;
#else
      inertia += d2;
#endif
    }
    rep.iterations++;
    rep.inertia = inertia;
    if (changed == 0) {
      rep.converged = 1;
      break;
    }
    rep.reseeded += reseed_empty(km, points, n, labels, dmin);
    for (size_t e = 0; e < row_elems; e++) km->centroids[e] = mean_of(km->sums[e], km->counts[e / dim]);
  }

  if (labels_out) memcpy(labels_out, labels, (size_t)n * sizeof(uint32_t));
  if (report) *report = rep;
  idra_arena_reset(workspace, m);
  return rep.converged ? IDRA_OK : IDRA_ENOCONV;
}
