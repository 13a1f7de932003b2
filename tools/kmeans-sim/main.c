/* idra-kmeans-sim: the thesis's K-means simulator (Appendix C.2) on the
 * command line. Points come from the command line, standard input or a
 * seeded generator; they are clustered online (one at a time, with the
 * threshold / max clusters / max points of idra/kmeans.h) or in batch
 * (k clusters). It prints what happened to each point and the clusters, and
 * with --out DIR writes points.csv and centroids.csv for
 * tools/plot/kmeans_sim.py, which draws Fig. C.2. Every CSV field is a
 * number (the plot helpers read floats):
 *   points.csv     x0..x{dim-1}, assigned (cluster at arrival / batch label),
 *                  outcome (idra_kmeans_outcome: 0 joined, 1 founded, 2 full,
 *                  3 at capacity, 4 too close; -1 in batch mode), cluster
 *                  (nearest centroid at the end: the colour of Fig. C.2)
 *   centroids.csv  id, count, x0..x{dim-1} */
#define _POSIX_C_SOURCE 200809L
#include <errno.h>
#include <limits.h>
#include <stdarg.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>

#include "idra/kmeans.h"
#include "idra/rng.h"

#define PROG "idra-kmeans-sim"

static const char usage[] =
  "usage: " PROG " [options] [POINT ...]\n"
  "Clusters points with libidra's bounded k-means (thesis Appendix C.2).\n"
  "A POINT is comma-separated coordinates, e.g. 0.1,0.25 (--dim of them).\n"
  "\n"
  "Online mode (the default): each point joins the nearest cluster closer than\n"
  "the threshold, or founds a new one while there is room; otherwise it is only\n"
  "assigned to its nearest cluster.\n"
  "  --threshold T       join radius, > 0 (default 0.3)\n"
  "  --max-clusters N    most clusters, 0..%d; 0 = %d (default 16)\n"
  "  --max-points N      points a cluster takes before it stops moving, 0 = no limit (default 0)\n"
  "  --min-distance D    never keep two centroids closer than D, 0 = off (default 0)\n"
  "  --metric M          euclidean or rms (sqrt of the mean squared difference) (default euclidean)\n"
  "Batch mode:\n"
  "  --k K               cluster all points into K clusters: Lloyd from a k-means++ start\n"
  "  --max-iter N        Lloyd passes at most (default 100)\n"
  "Points:\n"
  "  --dim N             coordinates per point, 1..%d (default 2)\n"
  "  --random N          add N random points, uniform in [0, 1) per coordinate\n"
  "  --seed S            seed of --random and of k-means++ (default 1)\n"
  "  --stdin             read more points from standard input, one per line\n"
  "                      (coordinates separated by commas or blanks; # starts a comment)\n"
  "Output:\n"
  "  --out DIR           write DIR/points.csv and DIR/centroids.csv (plot: tools/plot/kmeans_sim.py DIR)\n"
  "  --quiet             print only the cluster table\n"
  "  -h, --help          this text\n"
  "Exit status: 0 done, 1 a run-time failure, 2 bad arguments.\n";

static void print_usage(FILE *f) {
  fprintf(f, usage, IDRA_KMEANS_MAX_CLUSTERS, IDRA_KMEANS_MAX_CLUSTERS, IDRA_KMEANS_MAX_DIM);
}

/* Reports a usage error and exits with status 2. */
static void bad_args(const char *fmt, ...) {
  va_list ap;
  va_start(ap, fmt);
  fprintf(stderr, PROG ": ");
  vfprintf(stderr, fmt, ap);
  fprintf(stderr, "\n(" PROG " --help for usage)\n");
  va_end(ap);
  exit(2);
}

static void fail(const char *fmt, ...) {
  va_list ap;
  va_start(ap, fmt);
  fprintf(stderr, PROG ": ");
  vfprintf(stderr, fmt, ap);
  fprintf(stderr, "\n");
  va_end(ap);
  exit(1);
}

static double parse_double(const char *opt, const char *s) {
  char *end;
  errno = 0;
  double v = strtod(s, &end);
  if (end == s || *end || errno || !(v == v) || v > 1e9 || v < -1e9) bad_args("%s: '%s' is not a number", opt, s);
  return v;
}

static unsigned long parse_count(const char *opt, const char *s, unsigned long max) {
  char *end;
  errno = 0;
  if (*s == '-' || *s == '+') bad_args("%s: '%s' is not a count", opt, s);
  unsigned long v = strtoul(s, &end, 10);
  if (end == s || *end || errno) bad_args("%s: '%s' is not a count", opt, s);
  if (v > max) bad_args("%s: %lu is above %lu", opt, v, max);
  return v;
}

/* A growable list of points (dim coordinates each). */
typedef struct points {
  idra_s *v;
  size_t n, cap;
  uint32_t dim;
} points;

static idra_s *points_add(points *p) {
  if (p->n == p->cap) {
    size_t cap = p->cap ? 2 * p->cap : 64;
    idra_s *v = realloc(p->v, cap * p->dim * sizeof(idra_s));
    if (!v) fail("out of memory");
    p->v = v;
    p->cap = cap;
  }
  return p->v + p->n++ * p->dim;
}

/* Parses "x0,x1,..." into dim values; 0 on success. */
static int parse_point(const char *text, uint32_t dim, idra_s *out) {
  const char *s = text;
  for (uint32_t j = 0; j < dim; j++) {
    char *end;
    errno = 0;
    double v = strtod(s, &end);
    if (end == s || errno || !(v == v) || v > 1e6 || v < -1e6) return -1;
    out[j] = idra_from_double(v);
    s = end;
    while (*s == ' ' || *s == '\t') s++;
    if (j + 1 < dim && *s++ != ',') return -1;
  }
  return *s ? -1 : 0;
}

/* Rewrites a line of blank- or comma-separated fields as "a,b,c" (in place);
 * drops a # comment. Returns the number of fields. */
static int normalise_line(char *line) {
  char *hash = strchr(line, '#');
  if (hash) *hash = '\0';
  int fields = 0;
  char *w = line;
  for (char *tok = strtok(line, " ,\t\r\n"); tok; tok = strtok(NULL, " ,\t\r\n")) {
    if (fields++) *w++ = ',';
    size_t len = strlen(tok);
    memmove(w, tok, len);
    w += len;
  }
  *w = '\0';
  return fields;
}

/* Prints coordinates to 4 decimals (about the Q16.16 resolution), trailing zeros dropped. */
static void print_point(FILE *f, const idra_s *x, uint32_t dim) {
  for (uint32_t j = 0; j < dim; j++) {
    char buf[64];
    snprintf(buf, sizeof buf, "%.4f", idra_to_double(x[j]));
    size_t len = strlen(buf);
    while (len > 1 && buf[len - 1] == '0') buf[--len] = '\0';
    if (len > 1 && buf[len - 1] == '.') buf[--len] = '\0';
    if (!strcmp(buf, "-0")) strcpy(buf, "0");
    fprintf(f, "%s%s", j ? ", " : "", buf);
  }
}

/* Prints what happened to a point, e.g. "joined cluster 3". */
static void print_outcome(idra_kmeans_outcome o, uint32_t at) {
  switch (o) {
  case IDRA_KMEANS_JOINED: printf("joined cluster %u\n", at); return;
  case IDRA_KMEANS_FOUNDED: printf("founded cluster %u\n", at); return;
  case IDRA_KMEANS_FULL: printf("assigned to cluster %u (cluster full)\n", at); return;
  case IDRA_KMEANS_AT_CAPACITY: printf("assigned to cluster %u (no room for a new cluster)\n", at); return;
  case IDRA_KMEANS_TOO_CLOSE: printf("assigned to cluster %u (a centroid would come too close)\n", at); return;
  }
}

static FILE *open_out(const char *dir, const char *name) {
  size_t len = strlen(dir) + strlen(name) + 2;
  char *path = malloc(len);
  if (!path) fail("out of memory");
  snprintf(path, len, "%s/%s", dir, name);
  FILE *f = fopen(path, "w");
  if (!f) fail("cannot write %s: %s", path, strerror(errno));
  free(path);
  return f;
}

static void close_out(FILE *f, const char *dir, const char *name) {
  if (ferror(f) | fclose(f)) fail("writing %s/%s failed", dir, name);
}

int main(int argc, char **argv) {
  double threshold = 0.3, min_distance = 0;
  unsigned long max_clusters = 16, max_points = 0, k = 0, max_iter = 100, dim = 2, n_random = 0;
  unsigned long long seed = 1;
  int use_stdin = 0, quiet = 0, batch = 0;
  idra_kmeans_metric metric = IDRA_KMEANS_EUCLIDEAN;
  const char *out_dir = NULL;
  const char **point_args = calloc((size_t)argc, sizeof *point_args);
  int n_point_args = 0;
  if (!point_args) fail("out of memory");

  for (int i = 1; i < argc; i++) {
    const char *a = argv[i];
    if (!strcmp(a, "-h") || !strcmp(a, "--help")) {
      print_usage(stdout);
      free(point_args);
      return 0;
    }
    if (!strcmp(a, "--stdin")) {
      use_stdin = 1;
      continue;
    }
    if (!strcmp(a, "--quiet")) {
      quiet = 1;
      continue;
    }
    if (a[0] == '-' && a[1] == '-') {
      static const char *with_value[] = {"--threshold", "--min-distance", "--max-clusters", "--max-points", "--k",
                                         "--max-iter", "--dim", "--random", "--seed", "--out", "--metric"};
      int known = 0;
      for (size_t o = 0; o < sizeof with_value / sizeof with_value[0]; o++) known |= !strcmp(a, with_value[o]);
      if (!known) bad_args("unknown option %s", a);
      if (i + 1 >= argc) bad_args("%s needs a value", a);
      const char *v = argv[++i];
      if (!strcmp(a, "--threshold")) threshold = parse_double(a, v);
      else if (!strcmp(a, "--min-distance")) min_distance = parse_double(a, v);
      else if (!strcmp(a, "--max-clusters")) max_clusters = parse_count(a, v, IDRA_KMEANS_MAX_CLUSTERS);
      else if (!strcmp(a, "--max-points")) max_points = parse_count(a, v, UINT32_MAX);
      else if (!strcmp(a, "--k")) {
        k = parse_count(a, v, IDRA_KMEANS_MAX_CLUSTERS);
        batch = 1;
      } else if (!strcmp(a, "--max-iter")) max_iter = parse_count(a, v, 1000000);
      else if (!strcmp(a, "--dim")) dim = parse_count(a, v, IDRA_KMEANS_MAX_DIM);
      else if (!strcmp(a, "--random")) n_random = parse_count(a, v, 10000000);
      else if (!strcmp(a, "--seed")) seed = parse_count(a, v, ULONG_MAX);
      else if (!strcmp(a, "--out")) out_dir = v;
      else if (!strcmp(v, "euclidean") || !strcmp(v, "rms")) /* --metric, the only option left */
        metric = v[0] == 'r' ? IDRA_KMEANS_RMS : IDRA_KMEANS_EUCLIDEAN;
      else
        bad_args("--metric: '%s' is neither euclidean nor rms", v);
      continue;
    }
    if (a[0] == '-' && (a[1] < '0' || a[1] > '9') && a[1] != '.') bad_args("unknown option %s", a);
    point_args[n_point_args++] = a;
  }
  if (dim == 0) bad_args("--dim: must be at least 1");
  if (!(threshold > 0)) bad_args("--threshold: must be above 0");
  if (min_distance < 0) bad_args("--min-distance: must not be negative");
  if (batch && k == 0) bad_args("--k: must be at least 1");
  if (max_iter == 0) bad_args("--max-iter: must be at least 1");
  if (max_clusters == 0) max_clusters = IDRA_KMEANS_MAX_CLUSTERS;

  points pts = {NULL, 0, 0, (uint32_t)dim};
  for (int i = 0; i < n_point_args; i++)
    if (parse_point(point_args[i], pts.dim, points_add(&pts)))
      bad_args("point '%s' is not %lu comma-separated number%s", point_args[i], dim, dim > 1 ? "s" : "");
  if (use_stdin) {
    char line[4096];
    unsigned long lineno = 0;
    while (fgets(line, sizeof line, stdin)) {
      lineno++;
      if (normalise_line(line) == 0) continue;
      if (parse_point(line, pts.dim, points_add(&pts))) bad_args("stdin line %lu is not %lu numbers", lineno, dim);
    }
  }
  idra_rng rng;
  idra_rng_seed(&rng, seed, 0);
  for (unsigned long i = 0; i < n_random; i++) {
    idra_s *x = points_add(&pts);
    for (uint32_t j = 0; j < pts.dim; j++) x[j] = idra_rng_uniform01(&rng);
  }
  if (pts.n == 0) bad_args("no points: give POINTs, --random N or --stdin");
  if (pts.n > UINT32_MAX) bad_args("too many points");
  if (batch && k > pts.n) bad_args("--k %lu: more clusters than the %zu points", k, pts.n);
  if (batch && k > max_clusters) max_clusters = k;

  idra_kmeans_params p = idra_kmeans_default_params(pts.dim, (uint32_t)max_clusters);
  p.threshold = idra_from_double(threshold);
  p.min_centroid_distance = idra_from_double(min_distance);
  p.max_points = (uint32_t)max_points;
  p.metric = metric;
  if (!(p.threshold > 0)) bad_args("--threshold: %g is below the scalar resolution", threshold);
  size_t bytes = idra_kmeans_bytes(&p);
  void *mem = malloc(bytes);
  idra_arena arena;
  idra_kmeans km;
  if (!mem || idra_arena_init(&arena, mem, bytes) != IDRA_OK || idra_kmeans_init(&km, &p, &arena) != IDRA_OK)
    fail("cannot set up the clusterer");

  uint32_t *assigned = malloc(pts.n * sizeof *assigned);
  idra_kmeans_outcome *outcome = malloc(pts.n * sizeof *outcome);
  if (!assigned || !outcome) fail("out of memory");
  const uint32_t n = (uint32_t)pts.n;

  if (batch) {
    idra_kmeans_batch_params bp = {(uint32_t)k, (uint32_t)max_iter, NULL};
    size_t ws_bytes = idra_kmeans_batch_bytes(&p, n, (uint32_t)k);
    void *ws_mem = malloc(ws_bytes);
    idra_arena ws;
    if (!ws_mem || idra_arena_init(&ws, ws_mem, ws_bytes) != IDRA_OK) fail("out of memory");
    idra_kmeans_batch_report rep;
    int st = idra_kmeans_batch(&km, pts.v, n, &bp, &rng, &ws, assigned, &rep);
    if (st != IDRA_OK && st != IDRA_ENOCONV) fail("batch k-means failed: %s", idra_strerror(st));
    printf("batch: k = %lu, %u passes, %s, %u empty cluster(s) re-seeded, inertia %.6g (%s build)\n", k,
           rep.iterations, rep.converged ? "converged" : "stopped at --max-iter", rep.reseeded,
           idra_acc_to_double(rep.inertia), IDRA_SCALAR_NAME);
    for (uint32_t i = 0; i < n; i++) outcome[i] = IDRA_KMEANS_JOINED;
    if (!quiet)
      for (uint32_t i = 0; i < n; i++) {
        printf("point %u (", i);
        print_point(stdout, pts.v + (size_t)i * pts.dim, pts.dim);
        printf("): cluster %u\n", assigned[i]);
      }
    free(ws_mem);
  } else {
    printf("online: threshold %g (%s), max %u clusters, max %u points per cluster%s, min centroid distance %g "
           "(%s build)\n",
           threshold, metric == IDRA_KMEANS_RMS ? "rms" : "euclidean", p.max_clusters, p.max_points,
           p.max_points ? "" : " (no limit)", min_distance, IDRA_SCALAR_NAME);
    for (uint32_t i = 0; i < n; i++) {
      const idra_s *x = pts.v + (size_t)i * pts.dim;
      if (idra_kmeans_update(&km, x, &assigned[i], &outcome[i]) != IDRA_OK) fail("update failed");
      if (!quiet) {
        printf("point %u (", i);
        print_point(stdout, x, pts.dim);
        printf("): ");
        print_outcome(outcome[i], assigned[i]);
      }
    }
  }

  printf("clusters: %u\n", km.count);
  printf("%4s %7s  centroid\n", "id", "count");
  for (uint32_t c = 0; c < km.count; c++) {
    printf("%4u %7u  ", c, km.counts[c]);
    print_point(stdout, km.centroids + (size_t)c * pts.dim, pts.dim);
    printf("\n");
  }

  if (out_dir) {
    if (mkdir(out_dir, 0777) != 0 && errno != EEXIST) fail("cannot create %s: %s", out_dir, strerror(errno));
    FILE *f = open_out(out_dir, "points.csv");
    for (uint32_t j = 0; j < pts.dim; j++) fprintf(f, "x%u,", j);
    fprintf(f, "assigned,outcome,cluster\n");
    for (uint32_t i = 0; i < n; i++) {
      const idra_s *x = pts.v + (size_t)i * pts.dim;
      uint32_t nearest = 0;
      if (idra_kmeans_nearest(&km, x, &nearest, NULL) != IDRA_OK) fail("no clusters");
      for (uint32_t j = 0; j < pts.dim; j++) fprintf(f, "%.9g,", idra_to_double(x[j]));
      fprintf(f, "%u,%d,%u\n", assigned[i], batch ? -1 : (int)outcome[i], batch ? assigned[i] : nearest);
    }
    close_out(f, out_dir, "points.csv");
    f = open_out(out_dir, "centroids.csv");
    fprintf(f, "id,count");
    for (uint32_t j = 0; j < pts.dim; j++) fprintf(f, ",x%u", j);
    fprintf(f, "\n");
    for (uint32_t c = 0; c < km.count; c++) {
      fprintf(f, "%u,%u", c, km.counts[c]);
      for (uint32_t j = 0; j < pts.dim; j++) fprintf(f, ",%.9g", idra_to_double(km.centroids[(size_t)c * pts.dim + j]));
      fprintf(f, "\n");
    }
    close_out(f, out_dir, "centroids.csv");
    if (!quiet) printf("wrote %s/points.csv and %s/centroids.csv\n", out_dir, out_dir);
  }
  free(assigned);
  free(outcome);
  free(mem);
  free(pts.v);
  free(point_args);
  return 0;
}
