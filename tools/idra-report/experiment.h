/* Experiment files (config/experiments/NAME.ini): an experiment as data, the
 * unit a user edits. One file names the robot, the net and the scene, the
 * protocol (phases and their lengths, the training session, the baseline),
 * the target and the seeds; scripts/experiment.sh runs it and idra-report
 * scores it, neither with constants of its own. Read through the INI front
 * end (tools/common/ini_doc) and key tables (keys.h): every key once, every
 * error `file:line: [section] key: what is wrong`.
 *
 * Paths are relative to the experiment file. The target is the shape kind
 * the instinct taught (the thesis: the star); by default the one kind on
 * the board of the instinct phase, read from the scene; a board holding
 * several kinds needs `target =`. */
#ifndef IDRA_REPORT_EXPERIMENT_H
#define IDRA_REPORT_EXPERIMENT_H

#include <stdio.h>

#include "ini_doc.h"
#include "keys.h"
#include "scene.h"

#define EXPERIMENT_MAX_PHASES 8
#define EXPERIMENT_MAX_SEEDS 32
#define EXPERIMENT_PATH_MAX 1024

typedef enum experiment_kind { EXPERIMENT_NEW_GOALS = 1, EXPERIMENT_NEW_MOVEMENTS = 2 } experiment_kind;
extern const key_name experiment_kind_names[];

typedef struct experiment {
  char file[EXPERIMENT_PATH_MAX];
  char name[64];
  int kind;                            /* experiment_kind */
  const char *robot_text, *net_text, *scene_text, *seeds_text, *target_text, *phases_text;
  char robot[EXPERIMENT_PATH_MAX], net[EXPERIMENT_PATH_MAX], scene[EXPERIMENT_PATH_MAX]; /* resolved */
  int n_seeds;
  long seeds[EXPERIMENT_MAX_SEEDS];
  char split[32];                      /* development, held-out, or "" */
  char class_name[64];                 /* the variant's class, or "" */
  /* new goals (experiment 1) */
  char train_board[32];                /* shown while the network trains */
  int n_phases;
  char phases[EXPERIMENT_MAX_PHASES][32]; /* boards of the run's phases, in order */
  int instinct_phase;                  /* 1-based: the phase whose board triggers the instinct */
  int test_phase;                      /* 1-based: the phase the metrics score (the learned goal) */
  int phase_steps, short_phase_steps;
  int short_train_samples;             /* --short: samples of every module's ICA */
  int target;                          /* sim_shape_kind */
  /* new movements (experiment 2) */
  int run_steps, short_run_steps, last;
} experiment;

/* Reads path into x; 0, or the number of problems (each in errs). */
int experiment_load(const char *path, experiment *x, ini_errors *errs);

/* Prints every resolved key as `key = value` (for --check and scripts). */
void experiment_print(const experiment *x, FILE *out);

/* One resolved value by key (the names experiment_print uses); NULL if unknown. */
const char *experiment_get(const experiment *x, const char *key, char *buf, size_t n);

/* New goals: writes DIR/scene_train.ini (the scene showing train_board
 * only) and DIR/scene_run.ini (the scene with the experiment's phases,
 * short_phase_steps each when short_run). 0, or -1 when a file cannot be
 * read or written. */
int experiment_write_scenes(const experiment *x, const char *dir, int short_run);

/* The key tables of experiment files, for the reference. */
const key_table *const *experiment_tables(size_t *n);

#endif
