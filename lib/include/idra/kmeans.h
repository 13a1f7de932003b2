/* Bounded k-means (thesis §3.1.3, Appendix C "KMeansLib"): the clustering of
 * the Categorization Module (online, one point at a time) and of the Motor
 * System (batch, k clusters from collected samples).
 *
 * Memory is bounded: a clusterer holds at most max_clusters clusters of dim
 * elements (a sum, a centroid and a count per cluster) and never stores the
 * points it has seen. The thesis's C# library kept every point and re-ran
 * the assignment of all of them after each change (UpdateClusters); here a
 * point is absorbed into its cluster's running mean and forgotten, so memory
 * is max_clusters x dim whatever the length of the stream (per element a sum
 * and a centroid: 12 bytes in both builds, so 48 KiB for experiment 1's
 * 128 x 32; see idra_kmeans_bytes), and a cluster's
 * index never changes once it exists (the Ontogenetic weights and the motor
 * State-Action rows are indexed by it).
 *
 * Online mode (Appendix C DoKMeans(Point)), idra_kmeans_update():
 *   the nearest centroid (exact squared distance, ties to the lowest index)
 *   is found; if its distance is below `threshold` the point joins it: the
 *   cluster's sum and count grow and its centroid becomes sum / count (an
 *   exact running mean). Otherwise a new cluster is founded at the point
 *   while fewer than max_clusters exist. A point that neither joins nor
 *   founds is only assigned: its nearest cluster is reported, nothing moves.
 *   That happens when
 *     - the nearest cluster holds max_points points (0 = unlimited): a full
 *       cluster stops moving but still answers (Appendix C.2.2);
 *     - all max_clusters clusters exist (the rule; the C.2.2 text
 *       would still add the point to the nearest cluster, we do not, so a
 *       full set of categories keeps its meaning);
 *     - min_centroid_distance > 0 and the change would leave two centroids
 *       closer than it (thesis exp. 2: 0.3). We refuse the change rather than
 *       merge clusters: a founding whose nearest centroid is closer than
 *       min_centroid_distance, and a join whose new centroid would come that
 *       close to another centroid, are not made. Merging would delete a
 *       category index that other modules (Hebbian weights, behaviour table)
 *       already use. The check of a join costs one more pass over the
 *       centroids, and only when min_centroid_distance > 0.
 *
 * Distances ("the space the thresholds apply to", DESIGN.md §2, §7). The
 * metric is a parameter:
 *   IDRA_KMEANS_EUCLIDEAN  d = sqrt(sum_j (x_j - c_j)^2). Meant for vectors
 *       the caller L2-normalised (unit length), where d lies in [0, 2] and a
 *       threshold of 0.3 means "within about 17 degrees". This is what the
 *       experiment-1 prototype did (threshold 0.3 on L2-normalised ICA
 *       projections).
 *   IDRA_KMEANS_RMS  d = sqrt(sum_j (x_j - c_j)^2 / dim): a per-element
 *       distance whose meaning does not depend on dim, for inputs in natural
 *       units (e.g. joint angles in radians, thesis exp. 2 threshold 0.28).
 * threshold, min_centroid_distance and the activation width are all in the
 * metric's units. Batch mode and the nearest-centroid choice use the plain
 * squared distance (the metrics only rescale it, so the order is the same).
 *
 * Activations (eq. 3.2: y_i = rho(x, C_i), "normalised between zero and one"):
 *   IDRA_KMEANS_GAUSSIAN  y = exp(-d^2 / (2 width^2)); 1 at a centroid, 0.61
 *       at d = width. Experiment 1 used width 0.5 on L2-normalised vectors;
 *       the prototypes found a linear or a wider (> 0.6) activation made the
 *       signal rise everywhere.
 *   IDRA_KMEANS_LINEAR    y = max(0, 1 - d / width) (for comparison).
 *   Unused entries (index >= count) are 0. The Gaussian is computed from the
 *   squared distance (no square root: one rounding of the exponent).
 *
 * Cost: an update or a nearest query is one pass over the centroids, where a
 * partial-distance search leaves a centroid as soon as its running sum passes
 * the best so far (exact: same result as the full search); activations and
 * distances compute every distance in full.
 *
 * Range: every input element is clamped to +-IDRA_KMEANS_RANGE (1024 in
 * input units) before use, in both builds. Within that range all integer
 * arithmetic of the fixed build is exact: squared distances are exact
 * Q32.32 sums in 64 bits (up to IDRA_KMEANS_MAX_DIM = 1024 elements) and
 * cluster sums are exact Q16.16 sums in 64 bits (up to 2^32 points), so the
 * fixed build is bit-identical on every platform and centroids are the
 * correctly rounded means of what they absorbed.
 *
 * Batch mode (Appendix C DoKMeans(points, k)), idra_kmeans_batch(): Lloyd
 * iterations from a k-means++ initialisation drawn from a caller idra_rng
 * (same seed, same clusters), until an assignment pass changes nothing or
 * max_iter passes. An empty cluster is re-seeded with the point farthest from
 * its centroid among clusters of two or more points (ties: lowest index), so
 * every cluster keeps at least one point. The thesis split
 * the points into k equal groups instead; k-means++ is the deterministic,
 * well-behaved modern equivalent. Scratch memory comes from a workspace
 * arena sized by idra_kmeans_batch_bytes() and is released on return.
 *
 * State for saving: count, counts[] and sums[] (plain arrays in the struct)
 * are the whole learned state; centroids[] are derived from them.
 * idra_kmeans_restore() loads such a state and checks it. */
#ifndef IDRA_KMEANS_H
#define IDRA_KMEANS_H

#include <stddef.h>
#include <stdint.h>

#include "idra/arena.h"
#include "idra/rng.h"
#include "idra/scalar.h"
#include "idra/status.h"

#ifdef __cplusplus
extern "C" {
#endif

#ifndef IDRA_KMEANS_MAX_DIM
#define IDRA_KMEANS_MAX_DIM 1024 /* elements per point; at most 1024 (exact 64-bit sums) */
#endif
#ifndef IDRA_KMEANS_MAX_CLUSTERS
#define IDRA_KMEANS_MAX_CLUSTERS 4096 /* clusters per clusterer */
#endif

/* Input elements are clamped to [-IDRA_KMEANS_RANGE, IDRA_KMEANS_RANGE]
 * (fixed build: one LSB inside 1024, so differences stay below 2^27 LSB). */
#if IDRA_SCALAR_FIXED
#define IDRA_KMEANS_RANGE ((idra_s)((1 << 26) - 1))
#else
#define IDRA_KMEANS_RANGE 1024.0f
#endif

/* A cluster's sum of absorbed points, per element: fixed build int64_t in
 * Q16.16 (exact), float build double. */
#if IDRA_SCALAR_FIXED
typedef int64_t idra_kmeans_sum;
#else
typedef double idra_kmeans_sum;
#endif

/* The distance a threshold is compared with (see the file comment). */
typedef enum idra_kmeans_metric {
  IDRA_KMEANS_EUCLIDEAN = 0, /* sqrt(sum d_j^2): for caller-L2-normalised vectors */
  IDRA_KMEANS_RMS = 1,       /* sqrt(sum d_j^2 / dim): per-element, any dim */
} idra_kmeans_metric;

/* The activation function of eq. 3.2. */
typedef enum idra_kmeans_activation_kind {
  IDRA_KMEANS_GAUSSIAN = 0, /* exp(-d^2 / (2 width^2)) */
  IDRA_KMEANS_LINEAR = 1,   /* max(0, 1 - d / width) */
} idra_kmeans_activation_kind;

/* What idra_kmeans_update did with a point. Only JOINED and FOUNDED change
 * the clusters; the others only assign the point to its nearest cluster. */
typedef enum idra_kmeans_outcome {
  IDRA_KMEANS_JOINED = 0,      /* within threshold: the cluster's mean moved */
  IDRA_KMEANS_FOUNDED = 1,     /* a new cluster was made at the point */
  IDRA_KMEANS_FULL = 2,        /* within threshold, but the cluster holds max_points */
  IDRA_KMEANS_AT_CAPACITY = 3, /* beyond threshold, but max_clusters exist */
  IDRA_KMEANS_TOO_CLOSE = 4,   /* refused: would leave centroids closer than min_centroid_distance */
} idra_kmeans_outcome;

/* How a clusterer is made. */
typedef struct idra_kmeans_params {
  uint32_t dim;                 /* elements per point, 1..IDRA_KMEANS_MAX_DIM */
  uint32_t max_clusters;        /* capacity, 1..IDRA_KMEANS_MAX_CLUSTERS (exp. 1: 128, exp. 2: 10) */
  uint32_t max_points;          /* points a cluster absorbs before it stops moving; 0 = unlimited (exp. 2: 1000) */
  idra_kmeans_metric metric;    /* distance used by the thresholds and activations */
  idra_s threshold;             /* join radius in metric units, > 0 (exp. 1 prototype: 0.3; thesis exp. 2: 0.28) */
  idra_s min_centroid_distance; /* metric units, >= 0; 0 = no check (thesis exp. 2: 0.3) */
  idra_kmeans_activation_kind activation; /* eq. 3.2 function */
  idra_s width;                 /* activation width in metric units, > 0 (exp. 1 prototype: 0.5) */
} idra_kmeans_params;

/* A clusterer. Arrays live in the arena given to init; the struct points at
 * them. Rows/entries at index >= count are zero. */
typedef struct idra_kmeans {
  idra_kmeans_params params; /* copied at init */
  uint32_t count;            /* clusters in use, 0..max_clusters; indices are stable */
  idra_s *centroids;         /* max_clusters x dim, row-major: row i = sums_i / counts_i, rounded */
  idra_kmeans_sum *sums;     /* max_clusters x dim: sum of the (clamped) points cluster i absorbed */
  uint32_t *counts;          /* max_clusters: points cluster i absorbed (>= 1 when in use) */
  idra_s *scratch;           /* dim: tentative centroid of the min-distance check (internal) */
} idra_kmeans;

/* Experiment-1 settings for a dim-element input: Euclidean on L2-normalised
 * vectors, threshold 0.3, Gaussian width 0.5, no max_points, no min distance. */
idra_kmeans_params idra_kmeans_default_params(uint32_t dim, uint32_t max_clusters);

/* Arena bytes idra_kmeans_init needs (0 for invalid params). */
size_t idra_kmeans_bytes(const idra_kmeans_params *params);

/* Checks params and takes the arrays from the arena; starts with no clusters.
 * IDRA_EINVAL for bad params or NULL pointers, IDRA_ENOMEM if the arena is short. */
int idra_kmeans_init(idra_kmeans *km, const idra_kmeans_params *params, idra_arena *arena) IDRA_MUST_CHECK;

/* Forgets every cluster (count = 0, arrays zeroed); params stay. */
void idra_kmeans_clear(idra_kmeans *km);

/* Online step: x (dim elements) joins, founds or is assigned (see the file
 * comment). *index (may be NULL) receives the cluster the point belongs to
 * now, *outcome (may be NULL) what happened. IDRA_EINVAL for NULL km or x. */
int idra_kmeans_update(idra_kmeans *km, const idra_s *x, uint32_t *index, idra_kmeans_outcome *outcome)
    IDRA_MUST_CHECK;

/* Nearest cluster of x and its distance in metric units (either output may
 * be NULL). IDRA_ESTATE when there are no clusters yet. */
int idra_kmeans_nearest(const idra_kmeans *km, const idra_s *x, uint32_t *index, idra_s *distance)
    IDRA_MUST_CHECK;

/* Distances (metric units) from x to every cluster: writes d[0..count) and
 * returns count; entries past count are not touched (Appendix C getDistances). */
uint32_t idra_kmeans_distances(const idra_kmeans *km, const idra_s *x, idra_s *d);

/* Activations of every cluster for x (eq. 3.2): writes y[0..max_clusters),
 * y[i] in [0, 1] for i < count, 0 for the unused entries. */
void idra_kmeans_activations(const idra_kmeans *km, const idra_s *x, idra_s *y);

/* The activation of one distance (metric units) under params. */
idra_s idra_kmeans_activation(const idra_kmeans_params *params, idra_s distance);

/* Loads a saved state: count clusters with their sums (count x dim) and
 * counts. IDRA_ECORRUPT (clusterer unchanged) if count exceeds max_clusters,
 * a count is 0 or a mean lies outside +-IDRA_KMEANS_RANGE; IDRA_EINVAL for
 * NULL pointers. Centroids are recomputed. sums and counts may be km's own
 * arrays (a loader that decoded into them): then the state is checked and
 * completed in place (on IDRA_ECORRUPT the arrays keep what was written). */
int idra_kmeans_restore(idra_kmeans *km, uint32_t count, const idra_kmeans_sum *sums, const uint32_t *counts)
    IDRA_MUST_CHECK;

/* Batch settings. */
typedef struct idra_kmeans_batch_params {
  uint32_t k;            /* clusters wanted, 1..min(n_points, max_clusters) (exp. 2 motor clusters: 100) */
  uint32_t max_iter;     /* Lloyd passes at most, >= 1 */
  const uint32_t *start; /* NULL: k-means++ from rng; else k point indices (< n_points) to start from */
} idra_kmeans_batch_params;

/* What a batch run did. */
typedef struct idra_kmeans_batch_report {
  uint32_t iterations; /* assignment passes made */
  uint32_t reseeded;   /* empty clusters re-seeded, over all passes */
  int converged;       /* 1 when the last pass changed no assignment */
  idra_acc inertia;    /* sum over points of the squared (Euclidean) distance to their centroid */
} idra_kmeans_batch_report;

/* Workspace bytes idra_kmeans_batch (and idra_kmeans_plusplus) needs for
 * n_points points and k clusters of params->dim elements (0 if invalid). */
size_t idra_kmeans_batch_bytes(const idra_kmeans_params *params, uint32_t n_points, uint32_t k);

/* k-means++ seeding: chosen[0..k) receives k distinct indices into points
 * (n_points x dim, row-major); the first uniformly, each next one with
 * probability proportional to its squared distance to the nearest chosen
 * point (when every remaining point coincides with a chosen one, the lowest
 * unchosen index). Draws from rng. Scratch from workspace (released).
 * IDRA_EINVAL for bad sizes, IDRA_ENOMEM for a short workspace. */
int idra_kmeans_plusplus(const idra_s *points, uint32_t n_points, uint32_t dim, uint32_t k, idra_rng *rng,
                         idra_arena *workspace, uint32_t *chosen) IDRA_MUST_CHECK;

/* Batch k-means of points (n_points x dim): replaces the clusters of km by k
 * clusters (sums, counts and centroids of the final assignment), started
 * from idra_kmeans_plusplus(rng) or from bp->start. A point goes to its
 * nearest centroid; on a tie it keeps its cluster if that is among the
 * nearest, else takes the lowest index. labels (may be NULL) receives each
 * point's cluster (rng may be NULL when bp->start is given). The online limits (threshold, max_points, min distance)
 * do not apply here. Returns IDRA_OK when converged, IDRA_ENOCONV after max_iter
 * passes (the clusters are still the means of the last assignment, usable);
 * IDRA_EINVAL / IDRA_ENOMEM (km unchanged) for bad arguments / short workspace. */
int idra_kmeans_batch(idra_kmeans *km, const idra_s *points, uint32_t n_points,
                      const idra_kmeans_batch_params *bp, idra_rng *rng, idra_arena *workspace,
                      uint32_t *labels, idra_kmeans_batch_report *report) IDRA_MUST_CHECK;

#ifdef __cplusplus
}
#endif
#endif
