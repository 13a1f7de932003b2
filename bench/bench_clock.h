/* The benchmarks' clock and machine-load reading (host only; include after
 * defining _POSIX_C_SOURCE 200809L). */
#ifndef IDRA_BENCH_CLOCK_H
#define IDRA_BENCH_CLOCK_H

#include <stdio.h>
#include <time.h>

/* Monotonic time in seconds. */
static inline double bench_seconds(void) {
  struct timespec t;
  clock_gettime(CLOCK_MONOTONIC, &t);
  return (double)t.tv_sec + 1e-9 * (double)t.tv_nsec;
}

/* The 1-minute load average (Linux), or -1: says how shared the machine was. */
static inline double bench_load_average(void) {
  double l = -1;
  FILE *f = fopen("/proc/loadavg", "r");
  if (f) {
    if (fscanf(f, "%lf", &l) != 1) l = -1;
    fclose(f);
  }
  return l;
}

#endif
