#define _POSIX_C_SOURCE 200809L
/* Per-call time of the filters and the phylogenetic step on a 160 x 120 RGB
 * frame (32 x 32 log-polar, 9 harmonics), in the build it is linked with.
 * Prints ns per call and the ratio to a reference measured in the same run:
 * one plain pass summing the frame's 57,600 bytes. Not a test: timings vary
 * with the machine and its load. */
#include <stdio.h>
#include <string.h>
#include <time.h>

#include "bench_clock.h"

#include "idra/filters.h"
#include "idra/gaze.h"
#include "idra/phylogenetic.h"
#include "idra/rng.h"

enum { W = 160, H = 120 };

static _Alignas(16) uint8_t arena_buf[256 * 1024];
static uint8_t frame[W * H * 3];
static volatile uint32_t sink;

/* Best of 5 runs of n calls, ns per call. */
#define TIME_IT(label, n, stmt)                                       \
  do {                                                                \
    double best = 1e30;                                               \
    for (int run = 0; run < 5; run++) {                               \
      double t0 = bench_seconds();                                    \
      for (int it = 0; it < (n); it++) {                              \
        stmt;                                                         \
      }                                                               \
      double dt = (bench_seconds() - t0) * 1e9 / (n);                 \
      if (dt < best) best = dt;                                       \
    }                                                                 \
    results[count].name = (label);                                    \
    results[count].ns = best;                                         \
    count++;                                                          \
  } while (0)

int main(void) {
  struct {
    const char *name;
    double ns;
  } results[16];
  int count = 0;
  /* A view like experiment 1's: white, a black disc near the centre, a red
   * square and a slightly noisy background (camera-like, not pure noise). */
  idra_rng r;
  idra_rng_seed(&r, 1, 1);
  for (int y = 0; y < H; y++)
    for (int x = 0; x < W; x++) {
      uint8_t *p = frame + 3 * (y * W + x);
      int dx = x - 70, dy = y - 55, in_disc = dx * dx + dy * dy < 400, in_square = x > 110 && x < 140 && y > 20 && y < 50;
      for (int c = 0; c < 3; c++) {
        int v = in_disc ? 10 : in_square ? (c == 0 ? 220 : 30) : 240;
        p[c] = (uint8_t)(v + (int)idra_rng_below(&r, 8));
      }
    }
  idra_arena a;
  if (idra_arena_init(&a, arena_buf, sizeof arena_buf) != IDRA_OK) return 1;
  idra_logpolar_params lpp = idra_logpolar_default_params(W, H);
  idra_logpolar lp, lpc;
  idra_lpspectrum sp;
  idra_lpspectrum_params spp = idra_lpspectrum_default_params(W, H);
  if (idra_logpolar_init(&lp, &lpp, &a) != IDRA_OK) return 2;
  lpp.contrast = IDRA_CONTRAST_MINMAX;
  if (idra_logpolar_init(&lpc, &lpp, &a) != IDRA_OK) return 3;
  if (idra_lpspectrum_init(&sp, &spp, &a) != IDRA_OK) return 4;
  idra_phylogenetic_params php = idra_phylogenetic_default_params();
  idra_phylogenetic ph;
  if (idra_phylogenetic_init(&ph, &php) != IDRA_OK) return 5;
  idra_gaze_params gp = idra_gaze_default_params();
  idra_gaze gz;
  if (idra_gaze_init(&gz, &gp, 3) != IDRA_OK) return 6;
  static idra_s out[1024], sat[1024], spec[288];
  idra_image img = idra_image_packed(frame, W, H, IDRA_PIXEL_RGB8);
  int rc = 0;
  TIME_IT("reference: sum of frame bytes", 2000, {
    uint32_t s = 0;
    for (size_t i = 0; i < sizeof frame; i++) s += frame[i];
    sink += s;
  });
  TIME_IT("logpolar_gray", 20000, rc |= idra_logpolar_gray(&lp, &img, out));
  TIME_IT("logpolar_gray + minmax contrast", 20000, rc |= idra_logpolar_gray(&lpc, &img, out));
  TIME_IT("logpolar_saturation", 20000, rc |= idra_logpolar_saturation(&lp, &img, sat));
  TIME_IT("logpolar_gray_saturation (one pass)", 20000, rc |= idra_logpolar_gray_saturation(&lp, &img, out, sat));
  TIME_IT("logpolar_spectrum", 2000, rc |= idra_logpolar_spectrum(&sp, &img, spec));
  idra_filter_view views[IDRA_FILTER_KIND_COUNT] = {{0}};
  views[IDRA_FILTER_LOGPOLAR_SATURATION].data = sat;
  views[IDRA_FILTER_LOGPOLAR_SATURATION].len = 1024;
  idra_s signal, yaw, pitch;
  TIME_IT("phylogenetic step (saturation_fraction)", 100000, rc |= idra_phylogenetic_step(&ph, views, &signal));
  TIME_IT("gaze step", 100000, rc |= idra_gaze_step(&gz, signal, &yaw, &pitch));
  TIME_IT("exp-1 front end: gray_saturation + instinct", 20000, {
    rc |= idra_logpolar_gray_saturation(&lp, &img, out, sat);
    rc |= idra_phylogenetic_step(&ph, views, &signal);
  });
  if (rc) return 7;
  printf("filters, %s build, %dx%d RGB, 32x32 log-polar, arena used %zu bytes\n", IDRA_SCALAR_NAME, W, H, a.used);
  printf("  (logpolar map %zu B, spectrum %zu B)\n", idra_logpolar_bytes(&lpp), idra_lpspectrum_bytes(&spp));
  for (int i = 0; i < count; i++)
    printf("  %-46s %9.0f ns/call  %6.2f x reference\n", results[i].name, results[i].ns, results[i].ns / results[0].ns);
  return 0;
}
