/* idra-report: reads experiment logs (LCM event logs: idra-run's, or those
 * idra-sim and idra-core recorded, merged) and computes the metrics of the
 * thesis's experiments (DESIGN.md §6), writing CSV for the figures
 * (tools/plot/) and metrics JSON with provenance. Debian has no Python
 * LCM bindings, so the log is read here, in C, with lcm_eventlog_*.
 *
 *   idra-report commands LOG
 *       the commands of a log as hex lines (commands.h), for cmp.
 *   idra-report merge OUT LOG...
 *       one log from the logs idra-sim and idra-core wrote with --log
 *       (merge.h): every message once, in time-stamp order.
 *   idra-report count LOG CHANNEL
 *       prints how many events LOG holds on CHANNEL and the last seq (for
 *       scripts waiting until the last step is logged).
 *   idra-report exp1 --robot R --net N [--set S.K=V ...] --scene SCENE
 *                    --out DIR [--commit C] [--variant V] SEED=LOG ...
 *       per seed: DIR/seedS_steps.csv, the metrics; then DIR/metrics.json
 *       with per-seed values, median, min and max.
 *   idra-report exp2 --robot R --net N [--set S.K=V ...] --out DIR
 *                    [--commit C] [--last N] SEED=RUNLOG,RANDOMLOG ...
 *       per seed, over the last N (1,000) iterations of the policy run and
 *       of the random-movement baseline: the high-instinct share
 *       (phylogenetic > 0.8), the ball-visible and ball-centred shares
 *       (sim_truth_t; centred = projected centre within width/4 of the
 *       image centre, DESIGN §6) and their ratios policy / random (random
 *       share floored at one step of the window), table size and pick mix;
 *       DIR/seedS_steps.csv (both runs, with the learning curve per block
 *       of 500; the relevant column is that of the module driving the
 *       behavior, im3 in exp2.ini) and DIR/metrics.json.
 *
 * A log with a gap in the status seq (a lost message), or a step without
 * its joint state or ground truth, is refused: metrics over an incomplete
 * log would be silently wrong. */
#define _POSIX_C_SOURCE 200809L
#include <lcm/eventlog.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "config.h"
#include "exp1_metrics.h"
#include "experiment.h"
#include "commands.h"
#include "merge.h"
#include "suite.h"
#include "idra/gaze.h"
#include "idra/rng.h"
#include "idra_msgs.h"
#include "nao_kinematics.h"
#include "scene.h"

#define MAX_SEEDS EXPERIMENT_MAX_SEEDS /* one limit for the file's seeds and the logs given */
#define BASELINE_STEPS 100000

static const char usage[] =
    "usage: idra-report count LOG CHANNEL\n"
    "       idra-report commands LOG                  (the commands of a log, one hex line each)\n"
    "       idra-report merge OUT LOG...              (one log from the logs of each process: --log)\n"
    "       idra-report experiment FILE [--get KEY | --scenes DIR [--short]]\n"
    "                        (check an experiment file; print it, one value, or write its two scenes)\n"
    "       idra-report suite DIR                     (the R1-R4 table of every experiment run in DIR)\n"
    "       idra-report reference                     (the keys of experiment files, Markdown)\n"
    "       idra-report exp1 --robot R --net N [--set S.K=V ...] --scene SCENE --out DIR\n"
    "                        [--experiment FILE] [--commit C] [--prefix P] SEED=LOG ...\n"
    "       idra-report exp2 --robot R --net N [--set S.K=V ...] --out DIR [--commit C] [--prefix P]\n"
    "                        [--last N] SEED=RUNLOG,RANDOMLOG ...\n";

/* One step as the logs tell it. */
typedef struct step_rec {
  int64_t seq;
  int have_js, have_truth, have_status;
  double yaw, pitch;
  char board[SIM_SCENE_NAME_MAX];
  int phase;
  double gaze[2];
  int gaze_valid;
  double phylo, onto, relevant;
  uint32_t categories;
  /* experiment 2 */
  int ball_visible, ball_in_front, contact;
  double ball_image[2], hand[3];
  int32_t states, movements, pick, pick_kind;
} step_rec;

typedef struct steps {
  step_rec *v;
  int64_t first, n; /* v[i] is seq first + i */
  int64_t cap;
} steps;

static step_rec *at(steps *s, int64_t seq) {
  if (s->n == 0) s->first = seq;
  if (seq < s->first) return NULL;
  int64_t i = seq - s->first;
  if (i > 10000000) return NULL;
  if (i >= s->cap) {
    int64_t cap = (i + 1) * 2;
    s->v = realloc(s->v, (size_t)cap * sizeof *s->v);
    if (!s->v) abort();
    memset(s->v + s->cap, 0, (size_t)(cap - s->cap) * sizeof *s->v);
    s->cap = cap;
  }
  if (i >= s->n) s->n = i + 1;
  s->v[i].seq = seq;
  return &s->v[i];
}

static int cmd_count(const char *path, const char *channel) {
  lcm_eventlog_t *log = lcm_eventlog_create(path, "r");
  if (!log) return fprintf(stderr, "idra-report: cannot read %s\n", path), 1;
  long n = 0;
  long long last = -1;
  lcm_eventlog_event_t *ev;
  while ((ev = lcm_eventlog_read_next_event(log))) {
    if (!strcmp(ev->channel, channel)) {
      n++;
      if (ev->datalen >= 16) {
        /* every idra message starts with the fingerprint, then utime, then seq (big-endian) */
        const uint8_t *d = (const uint8_t *)ev->data + 16;
        long long seq = 0;
        for (int i = 0; i < 8; i++) seq = (seq << 8) | d[i];
        if (seq > last) last = seq;
      }
    }
    lcm_eventlog_free_event(ev);
  }
  lcm_eventlog_destroy(log);
  printf("%ld %lld\n", n, last);
  return 0;
}

/* Reads one log into per-step records; the signals are those of the net's
 * module `module` (the one driving the behavior), from the status of the
 * process that runs it: PREFIXSTATUS, or PREFIXSTATUS_NODE for a placed net.
 * Returns 0, or -1 with a reason on stderr. */
static int read_log(const char *path, const char *prefix, const cfg_all *cfg, int module, steps *out) {
  lcm_eventlog_t *log = lcm_eventlog_create(path, "r");
  if (!log) return fprintf(stderr, "idra-report: cannot read %s\n", path), -1;
  char c_js[96], c_truth[96], c_status[96];
  snprintf(c_js, sizeof c_js, "%sJOINT_STATE", prefix);
  snprintf(c_truth, sizeof c_truth, "%sSIM_TRUTH", prefix);
  const cfg_placement *pl = &cfg->net.placement;
  if (pl->n_nodes > 0 && pl->module_node[module] >= 0) snprintf(c_status, sizeof c_status, "%sSTATUS_%s", prefix, pl->nodes[pl->module_node[module]]);
  else snprintf(c_status, sizeof c_status, "%sSTATUS", prefix);
  idra_msg_limits lim = idra_msg_default_limits();
  lcm_eventlog_event_t *ev;
  long bad = 0;
  while ((ev = lcm_eventlog_read_next_event(log))) {
    if (!strcmp(ev->channel, c_js)) {
      idra_joint_state_t m;
      if (idra_msg_decode_joint_state(ev->data, (size_t)ev->datalen, &lim, &m) == IDRA_MSG_OK) {
        step_rec *r = at(out, m.seq);
        if (r) {
          for (int k = 0; k < m.num_joints; k++) {
            if (!strcmp(m.name[k], "HeadYaw")) r->yaw = m.position[k];
            if (!strcmp(m.name[k], "HeadPitch")) r->pitch = m.position[k];
          }
          r->have_js = 1;
        }
        idra_joint_state_t_decode_cleanup(&m);
      } else {
        bad++;
      }
    } else if (!strcmp(ev->channel, c_truth)) {
      idra_sim_truth_t m;
      if (idra_msg_decode_sim_truth(ev->data, (size_t)ev->datalen, &lim, &m) == IDRA_MSG_OK) {
        step_rec *r = at(out, m.seq);
        if (r) {
          snprintf(r->board, sizeof r->board, "%s", m.board);
          r->phase = m.phase;
          r->gaze_valid = m.gaze_valid;
          r->gaze[0] = m.gaze[0], r->gaze[1] = m.gaze[1];
          r->ball_visible = m.ball_visible, r->ball_in_front = m.ball_in_front, r->contact = m.contact;
          r->ball_image[0] = m.ball_image[0], r->ball_image[1] = m.ball_image[1];
          for (int k = 0; k < 3; k++) r->hand[k] = m.hand[k];
          r->have_truth = 1;
        }
        idra_sim_truth_t_decode_cleanup(&m);
      } else {
        bad++;
      }
    } else if (!strcmp(ev->channel, c_status)) {
      idra_status_t m;
      if (idra_msg_decode_status(ev->data, (size_t)ev->datalen, &lim, &m) == IDRA_MSG_OK) {
        step_rec *r = at(out, m.seq);
        if (r && m.num_modules > module) {
          r->phylo = m.modules[module].phylogenetic;
          r->onto = m.modules[module].ontogenetic;
          r->relevant = m.modules[module].relevant;
          r->categories = (uint32_t)m.modules[module].num_categories;
          r->states = m.behavior_states, r->movements = m.behavior_movements;
          r->pick = m.behavior_pick, r->pick_kind = m.behavior_pick_kind;
          r->have_status = 1;
        }
        idra_status_t_decode_cleanup(&m);
      } else {
        bad++;
      }
    }
    lcm_eventlog_free_event(ev);
  }
  lcm_eventlog_destroy(log);
  if (bad) fprintf(stderr, "idra-report: %s: %ld malformed messages ignored\n", path, bad);
  /* The steps the core answered: from the first status to the last, no gap. */
  int64_t lo = -1, hi = -1;
  for (int64_t i = 0; i < out->n; i++)
    if (out->v[i].have_status) {
      if (lo < 0) lo = i;
      hi = i;
    }
  if (lo < 0) return fprintf(stderr, "idra-report: %s: no status message\n", path), -1;
  for (int64_t i = lo; i <= hi; i++) {
    const step_rec *r = &out->v[i];
    if (!r->have_status || !r->have_js || !r->have_truth) {
      fprintf(stderr, "idra-report: %s: gap at seq %lld (%s%s%s missing): refusing an incomplete log\n", path,
              (long long)r->seq, r->have_status ? "" : "status ", r->have_js ? "" : "joint state ",
              r->have_truth ? "" : "ground truth");
      return -1;
    }
  }
  memmove(out->v, out->v + lo, (size_t)(hi - lo + 1) * sizeof *out->v);
  out->first += lo;
  out->n = hi - lo + 1;
  return 0;
}

/* What is at the fovea (DESIGN §6): a shape centre within 1/6 of the view
 * width of the image centre, by projecting the shape centres of the board
 * through the camera at these head angles (geometry only). */
static exp1_fovea fovea_of(const sim_scene *sc, int board, int target, double yaw, double pitch, int *shape) {
  *shape = -1;
  if (board < 0) return EXP1_FOVEA_NONE;
  sim_camera_model cam = sim_camera_nao(sc->camera_width, sc->camera_height);
  sim_pose pose;
  sim_nao_camera_pose(yaw, pitch, &pose);
  const sim_board *b = &sc->boards[board];
  double r = sc->camera_width / 6.0, cu = (sc->camera_width - 1) / 2.0, cv = (sc->camera_height - 1) / 2.0;
  for (int k = 0; k < b->n_shapes; k++) {
    double p[3], uv[2];
    sim_wall_to_torso(sc->wall_distance, b->cx + b->shapes[k].cx, b->cy + b->shapes[k].cy, p);
    if (!sim_camera_project(&cam, &pose, p, uv, NULL)) continue;
    if (hypot(uv[0] - cu, uv[1] - cv) < r) {
      *shape = k;
      return (int)b->shapes[k].kind == target ? EXP1_FOVEA_STAR : EXP1_FOVEA_OTHER;
    }
  }
  return EXP1_FOVEA_NONE;
}

/* R2's denominator: the share of steps with the star at the fovea over a
 * walk of BASELINE_STEPS with relevant = 0, on the board of phase 3, from
 * the gaze behaviour and the view geometry alone (no rendering). */
static double baseline_share(const sim_scene *sc, int board, int target, const cfg_robot_behavior *rb, uint64_t seed) {
  idra_gaze g;
  if (idra_gaze_init(&g, &rb->gaze, seed) != IDRA_OK) return 0;
  long hits = 0;
  for (long t = 0; t < BASELINE_STEPS; t++) {
    idra_s yaw, pitch;
    if (idra_gaze_step(&g, 0, &yaw, &pitch) != IDRA_OK) return 0;
    int shape;
    hits += fovea_of(sc, board, target, idra_to_double(yaw), idra_to_double(pitch), &shape) == EXP1_FOVEA_STAR;
  }
  return (double)hits / BASELINE_STEPS;
}

typedef struct seed_result {
  long seed;
  uint64_t hash;
  exp1_metrics m;
  long steps;
} seed_result;

/* ---- what exp1 and exp2 share: arguments, per-seed configuration, the
 * metrics JSON's provenance and its summary of medians ---- */

/* The arguments of `idra-report exp1|exp2`. */
typedef struct report_args {
  const char *robot, *net, *scene, *outdir, *commit, *prefix, *experiment;
  const char *sets[CFG_MAX_SETS];
  int n_sets;
  long last; /* exp2: iterations measured at the end of each run */
  int n_logs;
  long seeds[MAX_SEEDS];
  const char *logs[MAX_SEEDS][2]; /* exp1: [0] the log; exp2: the run and the random baseline */
  char pair[MAX_SEEDS][2048];
} report_args;

/* Parses the arguments after `idra-report EXP`: exp1 takes --scene and
 * SEED=LOG, exp2 --last and SEED=RUNLOG,RANDOMLOG. Returns 0, or 2 with a
 * message. */
static int parse_report_args(int argc, char **argv, int exp, report_args *a) {
  memset(a, 0, sizeof *a);
  a->commit = "unknown", a->prefix = "IDRA_", a->last = 1000;
  const char *want = exp == 1 ? "SEED=LOG" : "SEED=RUNLOG,RANDOMLOG";
  for (int i = 0; i < argc; i++) {
    const char *o = argv[i];
    const char *v = i + 1 < argc ? argv[i + 1] : NULL;
    if (!strcmp(o, "--robot") && v) a->robot = v, i++;
    else if (!strcmp(o, "--net") && v) a->net = v, i++;
    else if (!strcmp(o, "--scene") && v && exp == 1) a->scene = v, i++;
    else if (!strcmp(o, "--experiment") && v) a->experiment = v, i++;
    else if (!strcmp(o, "--out") && v) a->outdir = v, i++;
    else if (!strcmp(o, "--commit") && v) a->commit = v, i++;
    else if (!strcmp(o, "--prefix") && v) a->prefix = v, i++;
    else if (!strcmp(o, "--last") && v && exp == 2) {
      char *end;
      a->last = strtol(v, &end, 10), i++;
      if (*end || a->last < 1) return fprintf(stderr, "idra-report: --last '%s': a positive integer\n", v), 2;
    } else if (!strcmp(o, "--set") && v && a->n_sets < CFG_MAX_SETS - 2) a->sets[a->n_sets++] = v, i++; /* one slot for net.seed */
    else if (strchr(o, '=') && o[0] != '-' && a->n_logs < MAX_SEEDS) {
      char *end;
      int k = a->n_logs;
      a->seeds[k] = strtol(o, &end, 10);
      if (*end != '=') return fprintf(stderr, "idra-report: '%s': expected %s\n", o, want), 2;
      snprintf(a->pair[k], sizeof a->pair[k], "%s", end + 1);
      a->logs[k][0] = a->pair[k];
      if (exp == 2) {
        char *comma = strchr(a->pair[k], ',');
        if (!comma) return fprintf(stderr, "idra-report: '%s': expected %s\n", o, want), 2;
        *comma = '\0';
        a->logs[k][1] = comma + 1;
      }
      a->n_logs++;
    } else {
      return fprintf(stderr, "idra-report: exp%d: unexpected '%s'\n%s", exp, o, usage), 2;
    }
  }
  if (!a->robot || !a->net || !a->outdir || !a->n_logs || (exp == 1 && !a->scene)) return fputs(usage, stderr), 2;
  return 0;
}

/* The configuration of one seed's run: the files with the --set values
 * and net.seed=SEED. Returns 0, or 2 with the errors printed. */
static int load_seed_config(const report_args *a, long seed, cfg_all *cfg) {
  const char *sets[CFG_MAX_SETS];
  char seed_set[64];
  memcpy(sets, a->sets, sizeof(const char *) * (size_t)a->n_sets);
  snprintf(seed_set, sizeof seed_set, "net.seed=%ld", seed);
  sets[a->n_sets] = seed_set;
  ini_errors errs = {0};
  if (cfg_load(cfg, a->robot, a->net, sets, a->n_sets + 1, &errs)) {
    ini_errors_print(&errs, stderr);
    return 2;
  }
  ini_errors_free(&errs);
  return 0;
}

/* Opens DIR/metrics.json and writes its head up to the provenance's list of
 * --set values; the caller adds its own provenance fields and the seeds.
 * Returns the file (path in path), or NULL with a message. */
static FILE *json_begin(const report_args *a, const char *exp_name, char *path, size_t cap) {
  snprintf(path, cap, "%s/metrics.json", a->outdir);
  FILE *j = fopen(path, "w");
  if (!j) return fprintf(stderr, "idra-report: cannot write %s\n", path), NULL;
  fprintf(j, "{\n  \"experiment\": \"%s\",\n  \"provenance\": {\"commit\": \"%s\", \"variant\": \"%s\", \"robot\": \"%s\", "
             "\"net\": \"%s\", ",
          exp_name, a->commit, IDRA_SCALAR_FIXED ? "fixed" : "float", a->robot, a->net);
  if (a->scene) fprintf(j, "\"scene\": \"%s\", ", a->scene);
  fputs("\"sets\": [", j);
  for (int i = 0; i < a->n_sets; i++) fprintf(j, "%s\"%s\"", i ? ", " : "", a->sets[i]);
  fputc(']', j);
  return j;
}

/* The net's first behavior of robot-behavior kind `kind`: its index in
 * cfg->net.behaviors, or -1. Its signal_module is the module whose signals
 * the report reads (the one driving that behavior). */
static int first_behavior(const cfg_all *cfg, int kind) {
  for (int b = 0; b < cfg->net.n_behaviors; b++)
    if ((int)cfg->robot.behaviors[cfg->net.behaviors[b].robot_behavior].kind == kind) return b;
  return -1;
}

/* One metric over the seeds, for the summary. */
typedef struct metric {
  const char *name;  /* JSON key */
  const char *label; /* in the printed median line; NULL = JSON only */
  const char *unit;  /* after the printed median ("x" for ratios) */
  double v[MAX_SEEDS];
} metric;

static void stats(const double *v, int n, double *med, double *lo, double *hi) {
  *med = exp1_median(v, (size_t)n);
  *lo = *hi = n ? v[0] : 0;
  for (int i = 1; i < n; i++) *lo = fmin(*lo, v[i]), *hi = fmax(*hi, v[i]);
}

/* Closes the seeds list and writes the summary (median, min, max of every
 * metric over the n seeds), then closes the JSON; prints the median line of
 * the labelled metrics, the path and, if some were refused, how many. */
static void summary_end(FILE *j, const char *path, const metric *m, int n_metrics, int n, int refused,
                        const char *refused_what) {
  double med, lo, hi;
  fprintf(j, "  ],\n  \"summary\": {\n");
  for (int k = 0; k < n_metrics; k++) {
    stats(m[k].v, n, &med, &lo, &hi);
    fprintf(j, "    \"%s\": {\"median\": %.6g, \"min\": %.6g, \"max\": %.6g}%s\n", m[k].name, med, lo, hi,
            k + 1 < n_metrics ? "," : "");
  }
  fprintf(j, "  }\n}\n");
  fclose(j);
  /* the same summary as a table, for `idra-report suite` */
  char tsv[1100];
  snprintf(tsv, sizeof tsv, "%.*s/summary.tsv", (int)(strrchr(path, '/') ? strrchr(path, '/') - path : 1), path);
  FILE *t = fopen(tsv, "w");
  if (t) {
    fprintf(t, "metric\tmedian\tmin\tmax\tseeds\n");
    for (int k = 0; k < n_metrics; k++) {
      stats(m[k].v, n, &med, &lo, &hi);
      fprintf(t, "%s\t%.6g\t%.6g\t%.6g\t%d\n", m[k].name, med, lo, hi, n);
    }
    fclose(t);
  }
  printf("median over %d seed(s):", n);
  for (int k = 0, shown = 0; k < n_metrics; k++) {
    if (!m[k].label) continue;
    stats(m[k].v, n, &med, &lo, &hi);
    printf("%s%s %.2f%s [%.2f, %.2f]", shown++ ? "  " : " ", m[k].label, med, m[k].unit, lo, hi);
  }
  printf("\nwrote %s\n", path);
  if (refused) printf("%d %s refused (see above): the summary covers %d seed(s)\n", refused, refused_what, n);
}

static int cmd_exp1(int argc, char **argv) {
  static report_args a;
  if (parse_report_args(argc, argv, 1, &a)) return 2;
  /* The target and the scored board: the experiment file's, else the thesis's (the star on board A). */
  static experiment x;
  int target = SIM_SHAPE_STAR;
  const char *test_board = "A";
  if (a.experiment) {
    ini_errors errs = {0};
    if (experiment_load(a.experiment, &x, &errs)) return ini_errors_print(&errs, stderr), ini_errors_free(&errs), 2;
    ini_errors_free(&errs);
    if (x.kind != EXPERIMENT_NEW_GOALS) return fprintf(stderr, "idra-report: %s is not a new-goals experiment\n", a.experiment), 2;
    target = x.target, test_board = x.phases[x.test_phase - 1];
  }
  static sim_scene sc;
  if (sim_scene_load(a.scene, &sc, stderr)) return 2;
  int board_a = sim_scene_board(&sc, test_board);
  if (board_a < 0) return fprintf(stderr, "idra-report: %s has no board %s\n", a.scene, test_board), 2;
  int n_other = 0;
  for (int k = 0; k < sc.boards[board_a].n_shapes; k++) n_other += (int)sc.boards[board_a].shapes[k].kind != target;
  seed_result res[MAX_SEEDS];
  int n_res = 0, refused = 0;
  for (int li = 0; li < a.n_logs; li++) {
    cfg_all cfg;
    if (load_seed_config(&a, a.seeds[li], &cfg)) return 2;
    int gb = first_behavior(&cfg, PARAM_BEHAVIOR_GAZE);
    if (gb < 0) return fprintf(stderr, "idra-report: %s has no gaze behavior: not an experiment-1 net\n", a.net), 2;
    const cfg_robot_behavior *gaze = &cfg.robot.behaviors[cfg.net.behaviors[gb].robot_behavior];
    int module = cfg.net.behaviors[gb].signal_module;
    steps st = {0};
    if (read_log(a.logs[li][0], a.prefix, &cfg, module, &st)) {
      fprintf(stderr, "idra-report: seed %ld left out\n", a.seeds[li]);
      refused++;
      free(st.v);
      cfg_free(&cfg);
      continue;
    }
    exp1_step *rec = calloc((size_t)st.n, sizeof *rec);
    char csv[1024];
    snprintf(csv, sizeof csv, "%s/seed%ld_steps.csv", a.outdir, a.seeds[li]);
    FILE *f = fopen(csv, "w");
    if (!f || !rec) return fprintf(stderr, "idra-report: cannot write %s\n", csv), 1;
    fprintf(f, "seq,phase,board,yaw,pitch,gaze_x,gaze_y,fovea,shape,phylogenetic,ontogenetic,relevant,categories\n");
    for (int64_t i = 0; i < st.n; i++) {
      const step_rec *r = &st.v[i];
      int board = sim_scene_board(&sc, r->board), shape;
      exp1_fovea fv = fovea_of(&sc, board, target, r->yaw, r->pitch, &shape);
      rec[i].phase = r->phase + 1;
      rec[i].fovea = fv;
      rec[i].phylogenetic = r->phylo;
      rec[i].ontogenetic = r->onto;
      rec[i].categories = r->categories;
      fprintf(f, "%lld,%d,%d,%.6f,%.6f,%.5f,%.5f,%d,%d,%.5f,%.5f,%.5f,%u\n", (long long)r->seq, r->phase + 1, board,
              r->yaw, r->pitch, r->gaze_valid ? r->gaze[0] : (double)NAN, r->gaze_valid ? r->gaze[1] : (double)NAN, (int)fv, shape,
              r->phylo, r->onto, r->relevant, r->categories);
    }
    fclose(f);
    double base = baseline_share(&sc, board_a, target, gaze, (uint64_t)a.seeds[li] * 7919u + 1000003u);
    seed_result *sr = &res[n_res++];
    sr->seed = a.seeds[li], sr->hash = cfg.hash, sr->steps = (long)st.n;
    exp1_metrics_compute(rec, (size_t)st.n, base, &sr->m);
    exp1_metrics_r4(&sr->m, n_other);
    const exp1_metrics *m = &sr->m;
    printf("seed %ld: %ld steps; categories per phase %u %u %u; mean phylogenetic %.3f %.3f %.3f; "
           "R1 %.2f  R2 %.2f (%s share %.4f / baseline %.4f)  R3 %.2f  R4 %.2f\n",
           sr->seed, sr->steps, m->categories_created[0], m->categories_created[1], m->categories_created[2],
           m->mean_phylogenetic[0], m->mean_phylogenetic[1], m->mean_phylogenetic[2], m->r1, m->r2,
           sim_shape_kind_name((sim_shape_kind)target), m->star_share, m->baseline_share, m->r3, m->r4);
    free(rec);
    free(st.v);
    cfg_free(&cfg);
  }
  char path[1024];
  FILE *j = json_begin(&a, "exp1", path, sizeof path);
  if (!j) return 1;
  fprintf(j, ", \"baseline_steps\": %d, \"target\": \"%s\", \"test_board\": \"%s\"%s%s%s},\n  \"seeds\": [\n",
          BASELINE_STEPS, sim_shape_kind_name((sim_shape_kind)target), test_board, a.experiment ? ", \"experiment_file\": \"" : "",
          a.experiment ? a.experiment : "", a.experiment ? "\"" : "");
  for (int i = 0; i < n_res; i++) {
    const exp1_metrics *m = &res[i].m;
    fprintf(j,
            "    {\"seed\": %ld, \"config_hash\": \"%016llx\", \"steps\": %ld, \"categories_created\": [%u, %u, %u], "
            "\"mean_phylogenetic\": [%.5f, %.5f, %.5f], \"mean_ontogenetic\": [%.5f, %.5f, %.5f], "
            "\"phase3_fovea\": {\"star\": %u, \"other\": %u, \"none\": %u}, "
            "\"phase3_ontogenetic\": {\"star\": %.5f, \"other\": %.5f, \"none\": %.5f}, "
            "\"star_share\": %.5f, \"baseline_share\": %.5f, \"r1\": %.4f, \"r2\": %.4f, \"r3\": %.4f, \"r4\": %.4f}%s\n",
            res[i].seed, (unsigned long long)res[i].hash, res[i].steps, m->categories_created[0],
            m->categories_created[1], m->categories_created[2], m->mean_phylogenetic[0], m->mean_phylogenetic[1],
            m->mean_phylogenetic[2], m->mean_ontogenetic[0], m->mean_ontogenetic[1], m->mean_ontogenetic[2],
            m->p3_star, m->p3_other, m->p3_none, m->p3_onto_star, m->p3_onto_other, m->p3_onto_none, m->star_share,
            m->baseline_share, m->r1, m->r2, m->r3, m->r4, i + 1 < n_res ? "," : "");
  }
  metric m[7] = {{.name = "categories_phase1"}, {.name = "categories_phase2"}, {.name = "categories_phase3"},
                 {.name = "r1", .label = "R1", .unit = ""}, {.name = "r2", .label = "R2", .unit = ""},
                 {.name = "r3", .label = "R3", .unit = ""}, {.name = "r4", .label = "R4", .unit = ""}};
  for (int i = 0; i < n_res; i++) {
    for (int k = 0; k < 3; k++) m[k].v[i] = res[i].m.categories_created[k];
    m[3].v[i] = res[i].m.r1, m[4].v[i] = res[i].m.r2, m[5].v[i] = res[i].m.r3, m[6].v[i] = res[i].m.r4;
  }
  summary_end(j, path, m, 7, n_res, refused, "log(s)");
  sim_scene_free(&sc);
  return refused ? 1 : 0;
}

/* ---- experiment 2 ---- */

#define EXP2_BLOCK 500

/* Shares of one log over its last `last` steps. */
typedef struct exp2_shares {
  long steps, window;          /* steps in the log, steps measured */
  double high, visible, centred; /* shares of the window */
  int32_t states, movements;   /* table at the last step */
  long picks[4];               /* best, untried, new, random (pick -1) */
  long contacts;
} exp2_shares;

static int exp2_centred(const step_rec *r, int width, int height) {
  if (!r->ball_in_front || !r->ball_visible) return 0;
  return hypot(r->ball_image[0] - (width - 1) / 2.0, r->ball_image[1] - (height - 1) / 2.0) <= width / 4.0;
}

static void exp2_measure(const steps *st, long last, int width, int height, exp2_shares *o) {
  memset(o, 0, sizeof *o);
  o->steps = (long)st->n;
  int64_t from = st->n > last ? st->n - last : 0;
  o->window = (long)(st->n - from);
  for (int64_t i = from; i < st->n; i++) {
    const step_rec *r = &st->v[i];
    o->high += r->phylo > 0.8;
    o->visible += r->ball_visible;
    o->centred += exp2_centred(r, width, height);
    o->picks[r->pick < 0 ? 3 : (r->pick_kind >= 0 && r->pick_kind < 3 ? r->pick_kind : 3)]++;
    o->contacts += r->contact;
  }
  if (o->window) o->high /= o->window, o->visible /= o->window, o->centred /= o->window;
  if (st->n) o->states = st->v[st->n - 1].states, o->movements = st->v[st->n - 1].movements;
}

/* policy / random, the denominator floored at one step of the window (a
 * share of 0 under random movement would make every ratio infinite). */
static double exp2_ratio(double policy, double random, long window) {
  double floor = window ? 1.0 / (double)window : 1.0;
  return policy / (random > floor ? random : floor);
}

typedef struct exp2_result {
  long seed;
  uint64_t hash;
  exp2_shares run, rnd;
  double r_high, r_visible, r_centred;
} exp2_result;

static void exp2_json_shares(FILE *j, const char *name, const exp2_shares *s) {
  fprintf(j,
          "\"%s\": {\"steps\": %ld, \"window\": %ld, \"high_instinct\": %.5f, \"ball_visible\": %.5f, "
          "\"ball_centred\": %.5f, \"table_states\": %d, \"table_movements\": %d, "
          "\"picks\": {\"best\": %ld, \"untried\": %ld, \"new\": %ld, \"random\": %ld}, \"contacts\": %ld}",
          name, s->steps, s->window, s->high, s->visible, s->centred, s->states, s->movements, s->picks[0],
          s->picks[1], s->picks[2], s->picks[3], s->contacts);
}

static int cmd_exp2(int argc, char **argv) {
  static report_args a;
  if (parse_report_args(argc, argv, 2, &a)) return 2;
  exp2_result res[MAX_SEEDS];
  int n_res = 0, refused = 0;
  for (int li = 0; li < a.n_logs; li++) {
    cfg_all cfg;
    if (load_seed_config(&a, a.seeds[li], &cfg)) return 2;
    int width = 160, height = 120;
    for (int k = 0; k < cfg.robot.n_sensors; k++)
      if (cfg.robot.sensors[k].type == CFG_SENSOR_CAMERA)
        width = cfg.robot.sensors[k].width, height = cfg.robot.sensors[k].height;
    /* the signals of the module driving the (first dynamic) behavior: im3 in exp2.ini */
    int db = first_behavior(&cfg, PARAM_BEHAVIOR_DYNAMIC);
    int module = db >= 0 ? cfg.net.behaviors[db].signal_module : cfg.net.output;
    steps st[2] = {{0}, {0}};
    if (read_log(a.logs[li][0], a.prefix, &cfg, module, &st[0]) || read_log(a.logs[li][1], a.prefix, &cfg, module, &st[1])) {
      fprintf(stderr, "idra-report: seed %ld left out\n", a.seeds[li]);
      refused++;
      free(st[0].v), free(st[1].v);
      cfg_free(&cfg);
      continue;
    }
    exp2_result *r = &res[n_res++];
    memset(r, 0, sizeof *r);
    r->seed = a.seeds[li], r->hash = cfg.hash;
    exp2_measure(&st[0], a.last, width, height, &r->run);
    exp2_measure(&st[1], a.last, width, height, &r->rnd);
    r->r_high = exp2_ratio(r->run.high, r->rnd.high, r->rnd.window);
    r->r_visible = exp2_ratio(r->run.visible, r->rnd.visible, r->rnd.window);
    r->r_centred = exp2_ratio(r->run.centred, r->rnd.centred, r->rnd.window);
    char csv[1024];
    snprintf(csv, sizeof csv, "%s/seed%ld_steps.csv", a.outdir, a.seeds[li]);
    FILE *f = fopen(csv, "w");
    if (!f) return fprintf(stderr, "idra-report: cannot write %s\n", csv), 1;
    fprintf(f, "run,seq,phylogenetic,relevant,high,ball_visible,ball_centred,hand_x,hand_y,hand_z,contact,"
               "table_states,table_movements,pick,pick_kind,block_high\n");
    for (int k = 0; k < 2; k++) {
      double block = 0;
      for (int64_t i = 0; i < st[k].n; i++) {
        const step_rec *s = &st[k].v[i];
        if (i % EXP2_BLOCK == 0) { /* the learning curve: high-instinct share of the block starting here */
          long hits = 0, n = 0;
          for (int64_t j = i; j < st[k].n && j < i + EXP2_BLOCK; j++, n++) hits += st[k].v[j].phylo > 0.8;
          block = n ? (double)hits / n : 0;
        }
        fprintf(f, "%s,%lld,%.5f,%.5f,%d,%d,%d,%.4f,%.4f,%.4f,%d,%d,%d,%d,%d,%.4f\n", k ? "random" : "policy",
                (long long)s->seq, s->phylo, s->relevant, s->phylo > 0.8, s->ball_visible, exp2_centred(s, width, height),
                s->hand[0], s->hand[1], s->hand[2], s->contact, s->states, s->movements, s->pick, s->pick_kind, block);
      }
    }
    fclose(f);
    const exp2_shares *p = &r->run, *q = &r->rnd;
    long np = p->picks[0] + p->picks[1] + p->picks[2] + p->picks[3];
    printf("seed %ld: last %ld of %ld steps; high-instinct %.4f vs random %.4f (%.2fx); ball visible %.4f vs %.4f "
           "(%.2fx); centred %.4f vs %.4f (%.2fx); table %d states x %d movements; picks best %.0f%% untried %.0f%% "
           "new %.0f%% random %.0f%%\n",
           r->seed, p->window, p->steps, p->high, q->high, r->r_high, p->visible, q->visible, r->r_visible,
           p->centred, q->centred, r->r_centred, p->states, p->movements, np ? 100.0 * p->picks[0] / np : 0,
           np ? 100.0 * p->picks[1] / np : 0, np ? 100.0 * p->picks[2] / np : 0, np ? 100.0 * p->picks[3] / np : 0);
    free(st[0].v), free(st[1].v);
    cfg_free(&cfg);
  }
  char path[1024];
  FILE *j = json_begin(&a, "exp2", path, sizeof path);
  if (!j) return 1;
  fprintf(j, ", \"last\": %ld, \"high_threshold\": 0.8, \"centred_px\": \"width/4\"},\n  \"seeds\": [\n", a.last);
  for (int i = 0; i < n_res; i++) {
    fprintf(j, "    {\"seed\": %ld, \"config_hash\": \"%016llx\", ", res[i].seed, (unsigned long long)res[i].hash);
    exp2_json_shares(j, "policy", &res[i].run);
    fputs(", ", j);
    exp2_json_shares(j, "random", &res[i].rnd);
    fprintf(j, ", \"ratio_high_instinct\": %.4f, \"ratio_ball_visible\": %.4f, \"ratio_ball_centred\": %.4f}%s\n",
            res[i].r_high, res[i].r_visible, res[i].r_centred, i + 1 < n_res ? "," : "");
  }
  metric m[6] = {{.name = "high_instinct_policy"},
                 {.name = "high_instinct_random"},
                 {.name = "ratio_high_instinct", .label = "high-instinct", .unit = "x"},
                 {.name = "ratio_ball_visible", .label = "visible", .unit = "x"},
                 {.name = "ratio_ball_centred", .label = "centred", .unit = "x"},
                 {.name = "exploring_share", .label = "untried+new picks", .unit = ""}};
  int below = 0;
  for (int i = 0; i < n_res; i++) {
    const exp2_shares *p = &res[i].run;
    long np = p->picks[0] + p->picks[1] + p->picks[2] + p->picks[3];
    m[0].v[i] = res[i].run.high, m[1].v[i] = res[i].rnd.high;
    m[2].v[i] = res[i].r_high, m[3].v[i] = res[i].r_visible, m[4].v[i] = res[i].r_centred;
    m[5].v[i] = np ? (double)(p->picks[1] + p->picks[2]) / np : 0; /* the table still exploring at the end */
    below += res[i].r_high < 2.0;
  }
  if (n_res) {
    printf("seeds below 2x random (high-instinct): %d of %d", below, n_res);
    for (int i = 0; i < n_res; i++)
      if (res[i].r_high < 2.0) printf(" %ld (%.2fx)", res[i].seed, res[i].r_high);
    printf("\n");
  }
  summary_end(j, path, m, 6, n_res, refused, "seed(s)");
  return refused ? 1 : 0;
}

/* `idra-report experiment FILE [--get KEY]`: checks the file (exit 2 with
 * file:line errors), prints its resolved keys or the one asked for. */
static int cmd_experiment(int argc, char **argv) {
  int scenes = argc >= 3 && !strcmp(argv[1], "--scenes"), short_run = argc == 4 && !strcmp(argv[3], "--short");
  if (argc != 1 && !(argc == 3 && !strcmp(argv[1], "--get")) && !(scenes && (argc == 3 || short_run)))
    return fputs(usage, stderr), 2;
  static experiment x;
  ini_errors errs = {0};
  if (experiment_load(argv[0], &x, &errs)) {
    ini_errors_print(&errs, stderr);
    fprintf(stderr, "idra-report: %zu problem(s) in %s\n", errs.count, argv[0]);
    ini_errors_free(&errs);
    return 2;
  }
  ini_errors_free(&errs);
  if (argc == 1) return experiment_print(&x, stdout), 0;
  if (scenes) {
    if (x.kind != EXPERIMENT_NEW_GOALS) return fprintf(stderr, "idra-report: %s: --scenes is for new-goals experiments\n", argv[0]), 2;
    if (experiment_write_scenes(&x, argv[2], short_run)) return fprintf(stderr, "idra-report: cannot write the scenes in %s\n", argv[2]), 1;
    return 0;
  }
  char buf[EXPERIMENT_PATH_MAX];
  const char *v = experiment_get(&x, argv[2], buf, sizeof buf);
  if (!v) return fprintf(stderr, "idra-report: experiment: no key '%s'\n", argv[2]), 2;
  printf("%s\n", v);
  return 0;
}

int main(int argc, char **argv) {
  if (argc >= 4 && !strcmp(argv[1], "count")) return cmd_count(argv[2], argv[3]);
  if (argc == 3 && !strcmp(argv[1], "commands")) return report_commands(argv[2]);
  if (argc >= 4 && !strcmp(argv[1], "merge")) return report_merge(argv[2], (const char *const *)argv + 3, argc - 3);
  if (argc >= 3 && !strcmp(argv[1], "experiment")) return cmd_experiment(argc - 2, argv + 2);
  if (argc == 3 && !strcmp(argv[1], "suite")) return suite_report(argv[2]);
  if (argc == 2 && !strcmp(argv[1], "reference")) { /* the experiment files' keys (README) */
    size_t n;
    const key_table *const *t = experiment_tables(&n);
    keys_markdown(stdout, t, n);
    return 0;
  }
  if (argc >= 2 && !strcmp(argv[1], "exp1")) return cmd_exp1(argc - 2, argv + 2);
  if (argc >= 2 && !strcmp(argv[1], "exp2")) return cmd_exp2(argc - 2, argv + 2);
  fputs(usage, stderr);
  return 2;
}
