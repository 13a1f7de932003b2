#include "suite.h"

#include <dirent.h>
#include <stdlib.h>
#include <string.h>

#include "exp1_metrics.h"
#include "experiment.h"
#include "shapes.h"

#define SUITE_MAX_RUNS 256
#define SUITE_METRICS 4

static const char *const METRICS[SUITE_METRICS] = {"r1", "r2", "r3", "r4"};

/* One experiment run of the suite: DIR/NAME/ with experiment.ini and summary.tsv. */
typedef struct suite_run {
  char dir[512];
  char name[64], variant[64], split[32], class_name[64], target[32], feed[64];
  double med[SUITE_METRICS], lo[SUITE_METRICS], hi[SUITE_METRICS];
  int seeds;
} suite_run;

/* Reads DIR/summary.tsv's r1..r4 rows; 0, or -1 when the file or a row is missing. */
static int read_summary(const char *dir, suite_run *r) {
  char path[600];
  snprintf(path, sizeof path, "%s/summary.tsv", dir);
  FILE *f = fopen(path, "r");
  if (!f) return -1;
  char line[256];
  int found = 0;
  while (fgets(line, sizeof line, f)) {
    char name[64];
    double med, lo, hi;
    int n;
    if (sscanf(line, "%63s %lf %lf %lf %d", name, &med, &lo, &hi, &n) != 5) continue;
    for (int k = 0; k < SUITE_METRICS; k++)
      if (!strcmp(name, METRICS[k])) r->med[k] = med, r->lo[k] = lo, r->hi[k] = hi, r->seeds = n, found |= 1 << k;
  }
  fclose(f);
  return found == (1 << SUITE_METRICS) - 1 ? 0 : -1;
}

/* The net a run used, by its file's base name (exp1: the gray feed, exp1_spectrum: the spectrum feed). */
static void feed_of(const char *net, char *out, size_t n) {
  const char *b = strrchr(net, '/');
  b = b ? b + 1 : net;
  snprintf(out, n, "%.*s", (int)strcspn(b, "."), b);
}

/* The floor every variant must keep on R2-R4 (issue 14). */
#define SUITE_FLOOR 1.2

/* Per split and feed: the median over its runs of each run's median, the
 * worst run's R2-R4, and the runs below SUITE_FLOOR on any of them; printed
 * and written as the JSON's "splits". runs are sorted by split. */
static void summarise_splits(const suite_run *runs, int n, FILE *j) {
  fprintf(j, "  \"splits\": [\n");
  int first = 1;
  for (int i = 0; i < n; i++) {
    int seen = 0;
    for (int k = 0; k < i; k++) seen |= !strcmp(runs[k].split, runs[i].split) && !strcmp(runs[k].feed, runs[i].feed);
    if (seen) continue;
    static double v[SUITE_METRICS][SUITE_MAX_RUNS];
    double worst[SUITE_METRICS] = {0};
    int m = 0;
    char below[1024] = "";
    for (int k = i; k < n; k++) {
      const suite_run *r = &runs[k];
      if (strcmp(r->split, runs[i].split) || strcmp(r->feed, runs[i].feed)) continue;
      int low = 0;
      for (int q = 0; q < SUITE_METRICS; q++) {
        v[q][m] = r->med[q];
        if (m == 0 || r->med[q] < worst[q]) worst[q] = r->med[q];
        low |= q > 0 && r->med[q] < SUITE_FLOOR;
      }
      if (low) snprintf(below + strlen(below), sizeof below - strlen(below), "%s%s", below[0] ? " " : "", r->variant);
      m++;
    }
    double med[SUITE_METRICS];
    for (int q = 0; q < SUITE_METRICS; q++) med[q] = exp1_median(v[q], (size_t)m);
    printf("%-11s %-14s %2d runs: median R1 %.2f R2 %.2f R3 %.2f R4 %.2f; worst R2 %.2f R3 %.2f R4 %.2f; below %.1f: %s\n",
           runs[i].split, runs[i].feed, m, med[0], med[1], med[2], med[3], worst[1], worst[2], worst[3], SUITE_FLOOR,
           below[0] ? below : "none");
    fprintf(j, "%s    {\"split\": \"%s\", \"net\": \"%s\", \"runs\": %d", first ? "" : ",\n", runs[i].split,
            runs[i].feed, m);
    for (int q = 0; q < SUITE_METRICS; q++)
      fprintf(j, ", \"%s\": {\"median\": %.6g, \"worst\": %.6g}", METRICS[q], med[q], worst[q]);
    fprintf(j, ", \"below_floor\": \"%s\"}", below);
    first = 0;
  }
  fprintf(j, "\n  ]\n");
}

static int by_name(const void *a, const void *b) {
  const suite_run *x = a, *y = b;
  int c = strcmp(x->split, y->split);
  if (c) return c;
  c = strcmp(x->name, y->name);
  return c ? c : strcmp(x->feed, y->feed);
}

int suite_report(const char *dir) {
  DIR *d = opendir(dir);
  if (!d) return fprintf(stderr, "idra-report: suite: cannot read %s\n", dir), 2;
  static suite_run runs[SUITE_MAX_RUNS];
  int n = 0, missing = 0;
  struct dirent *e;
  while ((e = readdir(d)) && n < SUITE_MAX_RUNS) {
    if (e->d_name[0] == '.') continue;
    suite_run *r = &runs[n];
    memset(r, 0, sizeof *r);
    snprintf(r->dir, sizeof r->dir, "%s/%s", dir, e->d_name);
    char file[600];
    snprintf(file, sizeof file, "%s/experiment.ini", r->dir);
    FILE *probe = fopen(file, "r");
    if (!probe) continue; /* not a run folder */
    fclose(probe);
    static experiment x;
    ini_errors errs = {0};
    int bad = experiment_load(file, &x, &errs);
    ini_errors_free(&errs);
    if (bad || x.kind != EXPERIMENT_NEW_GOALS) continue;
    if (read_summary(r->dir, r)) {
      fprintf(stderr, "idra-report: suite: %s has no complete summary.tsv (the run failed or is running)\n", r->dir);
      missing++;
      continue;
    }
    snprintf(r->name, sizeof r->name, "%s", x.name);
    snprintf(r->split, sizeof r->split, "%s", x.split[0] ? x.split : "-");
    snprintf(r->class_name, sizeof r->class_name, "%s", x.class_name[0] ? x.class_name : "-");
    snprintf(r->target, sizeof r->target, "%s", x.target >= 0 ? sim_shape_kind_name((sim_shape_kind)x.target) : "?");
    feed_of(x.net, r->feed, sizeof r->feed);
    feed_of(x.scene, r->variant, sizeof r->variant); /* the variant: its scene, whatever the net */
    n++;
  }
  closedir(d);
  if (!n) return fprintf(stderr, "idra-report: suite: no finished experiment runs in %s\n", dir), 1;
  qsort(runs, (size_t)n, sizeof runs[0], by_name);
  char path[600];
  snprintf(path, sizeof path, "%s/suite.tsv", dir);
  FILE *t = fopen(path, "w");
  snprintf(path, sizeof path, "%s/suite.json", dir);
  FILE *j = fopen(path, "w");
  if (!t || !j) return fprintf(stderr, "idra-report: suite: cannot write in %s\n", dir), 1;
  fprintf(t, "name\tvariant\tsplit\tclass\ttarget\tnet\tseeds");
  for (int k = 0; k < SUITE_METRICS; k++) fprintf(t, "\t%s\t%s_min\t%s_max", METRICS[k], METRICS[k], METRICS[k]);
  fputc('\n', t);
  fprintf(j, "{\n  \"runs\": [\n");
  printf("%-30s %-11s %-20s %-9s %-14s %5s  %-20s %-20s %-20s %-20s\n", "run", "split", "class", "target", "net",
         "seeds", "R1 median [min,max]", "R2", "R3", "R4");
  for (int i = 0; i < n; i++) {
    const suite_run *r = &runs[i];
    fprintf(t, "%s\t%s\t%s\t%s\t%s\t%s\t%d", r->name, r->variant, r->split, r->class_name, r->target, r->feed, r->seeds);
    fprintf(j, "    {\"name\": \"%s\", \"variant\": \"%s\", \"split\": \"%s\", \"class\": \"%s\", \"target\": \"%s\", \"net\": \"%s\", \"seeds\": %d",
            r->name, r->variant, r->split, r->class_name, r->target, r->feed, r->seeds);
    printf("%-30s %-11s %-20s %-9s %-14s %5d ", r->name, r->split, r->class_name, r->target, r->feed, r->seeds);
    for (int k = 0; k < SUITE_METRICS; k++) {
      fprintf(t, "\t%.6g\t%.6g\t%.6g", r->med[k], r->lo[k], r->hi[k]);
      fprintf(j, ", \"%s\": {\"median\": %.6g, \"min\": %.6g, \"max\": %.6g}", METRICS[k], r->med[k], r->lo[k], r->hi[k]);
      char cell[64];
      snprintf(cell, sizeof cell, "%.2f [%.2f, %.2f]", r->med[k], r->lo[k], r->hi[k]);
      printf(" %-20s", cell);
    }
    fprintf(j, "}%s\n", i + 1 < n ? "," : "");
    fputc('\n', t);
    putchar('\n');
  }
  fprintf(j, "  ],\n");
  summarise_splits(runs, n, j);
  fprintf(j, "}\n");
  fclose(t);
  fclose(j);
  printf("wrote %s/suite.tsv and %s/suite.json (%d runs%s)\n", dir, dir, n, missing ? ", some incomplete: see above" : "");
  return missing ? 1 : 0;
}
