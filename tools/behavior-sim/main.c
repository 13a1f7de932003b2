/* idra-behavior-sim: the Behavior Simulation program of thesis Appendix D on
 * the command line. Primitives (Gaussian or cosine, count, sigma) and an
 * online k-means (threshold, max clusters, max points; 0 = no limit) are set
 * by options; each input is a state vector and a relevant signal
 * ("1,1,1,1,1 0.9"), given as argument pairs or, with no input arguments,
 * read from standard input one per line. For each input the state is
 * clustered (its cluster is the motor state), the State-Action table is
 * updated (the PREVIOUS state's cell gets this signal) and a movement is
 * chosen by the policy (default: Appendix D's order, untried -> best above
 * 0.8 -> new); the table and the chosen movement are printed. --out DIR
 * writes primitives.csv and movement.csv (the last chosen movement) for
 * tools/plot/behavior_sim.py, which draws the two charts of Fig. D.1. */
#include <errno.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>

#include "idra/behavior.h"
#include "idra/kmeans.h"
#include "idra/primitives.h"

#define PROG "idra-behavior-sim"
#define MAX_DIM 64
#define MAX_INPUTS 4096

static void usage(FILE *f) {
  fprintf(f,
          "usage: " PROG " [options] [STATE SIGNAL]...\n"
          "  STATE is comma-separated numbers (e.g. 1,1,1,1,1), SIGNAL the relevant signal in [0, 1].\n"
          "  With no STATE SIGNAL arguments, inputs are read from standard input, one 'STATE SIGNAL' a line.\n"
          "primitives:\n"
          "  --shape gaussian|cosine   primitive shape (default gaussian)\n"
          "  --count N                 primitives (default 5)\n"
          "  --sigma S                 Gaussian sigma on the 0..100 time axis (default 6.7)\n"
          "  --samples N               samples of a movement (default 101)\n"
          "k-means (0 = no limit):\n"
          "  --threshold T             join distance (Euclidean, default 0.5)\n"
          "  --max-clusters N          most clusters (default 0)\n"
          "  --max-points N            points per cluster (default 0)\n"
          "policy:\n"
          "  --policy appendix-d|thesis|capped|epsilon|counted   exploration rule (default appendix-d)\n"
          "  --select-threshold V      best-movement threshold (default 0.8)\n"
          "  --actuators N             joints a movement drives (default 1)\n"
          "  --max-movements N         table columns (default 64)\n"
          "  --seed N                  random seed of the movements (default 1)\n"
          "output:\n"
          "  --out DIR                 write DIR/primitives.csv and DIR/movement.csv\n"
          "  --help                    this text\n");
}

static int fail(const char *msg, const char *arg) {
  fprintf(stderr, PROG ": %s%s%s\n", msg, arg ? ": " : "", arg ? arg : "");
  return 2;
}

static int parse_uint(const char *s, unsigned long max, uint32_t *out) {
  char *end;
  errno = 0;
  unsigned long v = strtoul(s, &end, 10);
  if (errno || end == s || *end || v > max || s[0] == '-') return -1;
  *out = (uint32_t)v;
  return 0;
}
static int parse_real(const char *s, double *out) {
  char *end;
  errno = 0;
  double v = strtod(s, &end);
  if (errno || end == s || *end || !isfinite(v)) return -1;
  *out = v;
  return 0;
}

/* "1,2,3" -> values; returns the count or -1. */
static int parse_state(const char *s, double *v) {
  int n = 0;
  const char *p = s;
  for (;;) {
    char *end;
    errno = 0;
    double x = strtod(p, &end);
    if (errno || end == p || !isfinite(x) || n >= MAX_DIM) return -1;
    v[n++] = x;
    if (*end == 0) return n;
    if (*end != ',') return -1;
    p = end + 1;
  }
}

typedef struct sim {
  idra_primitives bank;
  idra_kmeans km;
  idra_behavior beh;
  idra_rng rng;
  uint32_t dim, inputs;
  int32_t last_movement;
} sim;

static void print_table(const sim *s) {
  const idra_behavior *b = &s->beh;
  printf("table: %u states x %u movements ('-' untried)\n", b->n_states_seen, b->n_movements);
  printf("state");
  for (uint32_t m = 0; m < b->n_movements; m++) printf(" %6s%u", "m", m);
  printf("\n");
  for (uint32_t st = 0; st < b->params.max_states; st++) {
    if (!b->state_seen[st]) continue;
    printf("%5u", st);
    for (uint32_t m = 0; m < b->n_movements; m++) {
      uint32_t visits;
      idra_s v = idra_behavior_cell(b, st, m, &visits);
      if (visits)
        printf(" %7.3f", idra_to_double(v));
      else
        printf(" %7s", "-");
    }
    printf("\n");
  }
}

static const char *kind_name(idra_pick_kind k) {
  return k == IDRA_PICK_BEST ? "best" : k == IDRA_PICK_UNTRIED ? "untried" : "new";
}
static const char *outcome_name(idra_kmeans_outcome o) {
  switch (o) {
  case IDRA_KMEANS_JOINED: return "joined";
  case IDRA_KMEANS_FOUNDED: return "founded";
  case IDRA_KMEANS_FULL: return "assigned, cluster full";
  case IDRA_KMEANS_AT_CAPACITY: return "assigned, no room for a new cluster";
  default: return "assigned";
  }
}

/* Parses one input into v and sig; *dim is the first input's length (0:
 * none yet, then set). Returns the state's length, or -2 for a bad input. */
static int parse_input(const char *state_text, const char *signal_text, uint32_t *dim, double *v, double *sig) {
  int n = parse_state(state_text, v);
  if (n < 0) return -fail("bad state (want comma-separated numbers)", state_text);
  if (parse_real(signal_text, sig) || *sig < 0 || *sig > 1) return -fail("bad signal (want a number in [0, 1])", signal_text);
  if (*dim == 0) *dim = (uint32_t)n;
  if ((uint32_t)n != *dim) return -fail("state has another length than the first input", state_text);
  return n;
}

/* One input: returns 0, or 2 for a bad input. */
static int feed(sim *s, const char *state_text, const char *signal_text) {
  double v[MAX_DIM], sig;
  int n = parse_input(state_text, signal_text, &s->dim, v, &sig);
  if (n < 0) return -n;
  if (s->inputs >= MAX_INPUTS) return fail("too many inputs", NULL);
  idra_s x[MAX_DIM];
  for (int i = 0; i < n; i++) x[i] = idra_from_double(v[i]);
  if (s->inputs == 0) {
    /* the k-means needs the state's length: build it at the first input */
    static uint8_t km_buf[1 << 22];
    idra_arena a;
    if (idra_arena_init(&a, km_buf, sizeof km_buf) != IDRA_OK) return fail("arena", NULL);
    if (idra_kmeans_init(&s->km, &s->km.params, &a) != IDRA_OK) return fail("k-means settings rejected", NULL);
  }
  uint32_t cluster;
  idra_kmeans_outcome oc;
  if (idra_kmeans_update(&s->km, x, &cluster, &oc) != IDRA_OK) return fail("k-means update failed", NULL);
  idra_behavior_choice ch;
  if (idra_behavior_step(&s->beh, cluster, idra_from_double(sig), &s->rng, &ch) != IDRA_OK)
    return fail("behavior step failed", NULL);
  printf("input %u: state (%s) signal %g -> cluster %u (%s)\n", s->inputs, state_text, sig, cluster, outcome_name(oc));
  printf("chosen movement %u (%s): weights", ch.movement, kind_name(ch.kind));
  const uint32_t per = s->beh.params.n_actuators * s->beh.params.n_primitives;
  for (uint32_t i = 0; i < per; i++) printf("%s%.4f", i ? ", " : " ", idra_to_double(ch.weights[i]));
  printf("\n");
  print_table(s);
  s->last_movement = (int32_t)ch.movement;
  s->inputs++;
  return 0;
}

static int write_csv(const sim *s, const char *dir) {
  if (mkdir(dir, 0777) != 0 && errno != EEXIST) return fail("cannot create", dir);
  char path[4096];
  const idra_primitives_params *pp = &s->bank.params;
  snprintf(path, sizeof path, "%s/primitives.csv", dir);
  FILE *f = fopen(path, "w");
  if (!f) return fail("cannot write", path);
  fprintf(f, "t");
  for (uint32_t i = 0; i < pp->count; i++) fprintf(f, ",p_%u", i);
  fprintf(f, "\n");
  for (uint32_t k = 0; k < pp->samples; k++) {
    fprintf(f, "%.6g", idra_to_double(idra_primitives_time(pp, k)));
    for (uint32_t i = 0; i < pp->count; i++) fprintf(f, ",%.6g", idra_to_double(s->bank.table[i * pp->samples + k]));
    fprintf(f, "\n");
  }
  if (fclose(f)) return fail("cannot write", path);
  snprintf(path, sizeof path, "%s/movement.csv", dir);
  f = fopen(path, "w");
  if (!f) return fail("cannot write", path);
  const uint32_t A = s->beh.params.n_actuators;
  fprintf(f, "t");
  for (uint32_t a = 0; a < A; a++) fprintf(f, ",a_%u", a);
  fprintf(f, "\n");
  static idra_s prof[IDRA_BEHAVIOR_MAX_ACTUATORS * IDRA_PRIMITIVES_MAX_SAMPLES];
  int have = s->last_movement >= 0 &&
             idra_behavior_profiles(&s->beh, &s->bank, (uint32_t)s->last_movement, prof) == IDRA_OK;
  for (uint32_t k = 0; k < pp->samples; k++) {
    fprintf(f, "%.6g", idra_to_double(idra_primitives_time(pp, k)));
    for (uint32_t a = 0; a < A; a++) fprintf(f, ",%.6g", have ? idra_to_double(prof[a * pp->samples + k]) : 0.0);
    fprintf(f, "\n");
  }
  if (fclose(f)) return fail("cannot write", path);
  return 0;
}

int main(int argc, char **argv) {
  idra_primitives_params pp = idra_primitives_default_params(101);
  double threshold = 0.5, select = 0.8, sigma = 6.7;
  uint32_t max_clusters = 0, max_points = 0, actuators = 1, max_movements = 64, seed = 1;
  idra_explore_rule rule = IDRA_EXPLORE_APPENDIX_D;
  const char *out = NULL;
  const char *inputs[2 * MAX_INPUTS];
  int n_inputs = 0;
  for (int i = 1; i < argc; i++) {
    const char *a = argv[i];
    const char *v = i + 1 < argc ? argv[i + 1] : NULL;
    if (!strcmp(a, "--help")) {
      usage(stdout);
      return 0;
    }
    if (!strncmp(a, "--", 2)) {
      if (!v) return fail("option needs a value", a);
      i++;
      int bad = 0;
      if (!strcmp(a, "--shape")) {
        if (!strcmp(v, "gaussian")) pp.shape = IDRA_PRIMITIVE_GAUSSIAN;
        else if (!strcmp(v, "cosine")) pp.shape = IDRA_PRIMITIVE_COSINE;
        else bad = 1;
      } else if (!strcmp(a, "--count")) bad = parse_uint(v, IDRA_PRIMITIVES_MAX_COUNT, &pp.count) || pp.count == 0;
      else if (!strcmp(a, "--sigma")) bad = parse_real(v, &sigma) || sigma <= 0;
      else if (!strcmp(a, "--samples")) bad = parse_uint(v, IDRA_PRIMITIVES_MAX_SAMPLES, &pp.samples) || pp.samples == 0;
      else if (!strcmp(a, "--threshold")) bad = parse_real(v, &threshold) || threshold <= 0;
      else if (!strcmp(a, "--max-clusters")) bad = parse_uint(v, IDRA_BEHAVIOR_MAX_STATES, &max_clusters);
      else if (!strcmp(a, "--max-points")) bad = parse_uint(v, UINT32_MAX, &max_points);
      else if (!strcmp(a, "--select-threshold")) bad = parse_real(v, &select);
      else if (!strcmp(a, "--actuators")) bad = parse_uint(v, IDRA_BEHAVIOR_MAX_ACTUATORS, &actuators) || actuators == 0;
      else if (!strcmp(a, "--max-movements"))
        bad = parse_uint(v, IDRA_BEHAVIOR_MAX_MOVEMENTS, &max_movements) || max_movements == 0;
      else if (!strcmp(a, "--seed")) bad = parse_uint(v, UINT32_MAX, &seed);
      else if (!strcmp(a, "--out")) out = v;
      else if (!strcmp(a, "--policy")) {
        if (!strcmp(v, "appendix-d")) rule = IDRA_EXPLORE_APPENDIX_D;
        else if (!strcmp(v, "thesis")) rule = IDRA_EXPLORE_THESIS;
        else if (!strcmp(v, "capped")) rule = IDRA_EXPLORE_CAPPED;
        else if (!strcmp(v, "epsilon")) rule = IDRA_EXPLORE_EPSILON;
        else if (!strcmp(v, "counted")) rule = IDRA_EXPLORE_COUNTED;
        else bad = 1;
      } else
        return fail("unknown option", a);
      if (bad) return fail("bad value for", a);
      continue;
    }
    if (n_inputs >= 2 * MAX_INPUTS) return fail("too many inputs", NULL);
    inputs[n_inputs++] = a;
  }
  if (n_inputs % 2) return fail("inputs come in pairs: STATE SIGNAL", inputs[n_inputs - 1]);
  /* every argument input is checked before anything runs or prints */
  uint32_t dim0 = 0;
  for (int i = 0; i < n_inputs; i += 2) {
    double v[MAX_DIM], sig;
    if (parse_input(inputs[i], inputs[i + 1], &dim0, v, &sig) < 0) return 2;
  }
  pp.sigma = idra_from_double(sigma);

  static sim s;
  static uint8_t buf[1 << 24];
  idra_arena arena;
  if (idra_arena_init(&arena, buf, sizeof buf) != IDRA_OK) return fail("arena", NULL);
  if (idra_primitives_init(&s.bank, &pp, &arena) != IDRA_OK) return fail("primitive settings rejected", NULL);
  const uint32_t rows = max_clusters ? max_clusters : IDRA_BEHAVIOR_MAX_STATES;
  idra_behavior_params bp = idra_behavior_default_params(actuators, pp.count, rows, max_movements);
  bp.explore = rule;
  bp.select_threshold = idra_from_double(select);
  if (idra_behavior_init(&s.beh, &bp, &arena) != IDRA_OK) return fail("policy settings rejected", NULL);
  /* the k-means is built at the first input, when the state's length is known */
  s.km.params = idra_kmeans_default_params(1, rows);
  s.km.params.threshold = idra_from_double(threshold);
  s.km.params.max_points = max_points;
  s.last_movement = -1;
  idra_rng_seed(&s.rng, seed, 0);
  printf("primitives: %u %s, sigma %g, %u samples; k-means threshold %g, max clusters %u, max points %u\n",
         pp.count, pp.shape == IDRA_PRIMITIVE_COSINE ? "cosine" : "gaussian", sigma, pp.samples, threshold,
         max_clusters, max_points);

  int rc = 0;
  if (n_inputs) {
    for (int i = 0; i < n_inputs && !rc; i += 2) {
      s.km.params.dim = s.dim ? s.dim : (uint32_t)parse_state(inputs[i], (double[MAX_DIM]){0});
      rc = feed(&s, inputs[i], inputs[i + 1]);
    }
  } else {
    char line[4096];
    while (!rc && fgets(line, sizeof line, stdin)) {
      char st[4096], sg[4096], extra[2];
      line[strcspn(line, "\r\n")] = 0;
      if (line[0] == 0 || line[0] == '#') continue;
      if (sscanf(line, "%4095s %4095s %1s", st, sg, extra) != 2) {
        rc = fail("bad input line (want 'STATE SIGNAL')", line);
        break;
      }
      s.km.params.dim = s.dim ? s.dim : (uint32_t)parse_state(st, (double[MAX_DIM]){0});
      rc = feed(&s, st, sg);
    }
  }
  if (!rc && out) rc = write_csv(&s, out);
  return rc;
}
