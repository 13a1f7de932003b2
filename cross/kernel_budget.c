/* M4 instructions per call of the hot kernels (issue 18's hot spots),
 * counted on the emulated board with -icount shift=0 (board/icount.h):
 *   kmeans_update   idra_kmeans_update, 128 clusters x 32 dims, points that
 *                   join (the shape of bench_kmeans' online benchmark: the
 *                   first 128 points found the clusters, the rest are noisy
 *                   copies on the unit sphere)
 *   gray_saturation idra_logpolar_gray_saturation, 160 x 120 RGB8, 32 x 32 cells
 *   spectrum        idra_logpolar_spectrum with nao_sim.ini's [filter spectrum]
 *   blurred         idra_logpolar_blurred, the same filter (its first step:
 *                   half-res image, recentring, every ring's blurred samples)
 *   ica_project     idra_ica_project, 32 x 1,024 (an untrained-shape model)
 * The frames are test/replay_world's board C. Prints one JSON line. */
#include <stdio.h>
#include <string.h>

#include "icount.h"
#include "idra/filters.h"
#include "idra/ica.h"
#include "idra/kmeans.h"
#include "idra/rng.h"
#include "idra/vec.h"
#include "replay_world.h"

enum { K = 128, D = 32, POINTS = 1000, FRAMES = 8 };

static idra_s centres[K * D], point[D];
static _Alignas(16) uint8_t arena_buf[160 * 1024];
static uint8_t frame[REPLAY_W * REPLAY_H * 3];
static idra_s out_a[1024], out_b[1024];

static uint64_t kmeans_update(void) {
  idra_arena a;
  idra_kmeans km;
  idra_kmeans_params p = idra_kmeans_default_params(D, K);
  if (idra_arena_init(&a, arena_buf, sizeof arena_buf) || idra_kmeans_init(&km, &p, &a)) return 0;
  idra_rng r;
  idra_rng_seed(&r, 1, 1);
  for (int i = 0; i < K * D; i++) centres[i] = idra_rng_gauss(&r);
  for (int k = 0; k < K; k++)
    if (idra_vec_normalize(centres + k * D, centres + k * D, D) != IDRA_OK) return 0;
  uint64_t total = 0;
  uint32_t at;
  idra_kmeans_outcome what;
  for (int t = 0; t < K + POINTS; t++) {
    const idra_s *c = centres + (t < K ? t : (int)idra_rng_below(&r, K)) * D;
    for (int j = 0; j < D; j++) point[j] = t < K ? c[j] : idra_add(c[j], idra_mul(IDRA_C(0.1), idra_rng_gauss(&r)));
    if (idra_vec_normalize(point, point, D) != IDRA_OK) return 0;
    uint64_t t0 = icount_now();
    if (idra_kmeans_update(&km, point, &at, &what) != IDRA_OK) return 0;
    if (t >= K) total += icount_now() - t0;
  }
  return total / POINTS;
}

/* Mean instructions of FRAMES calls of a filter on frames of board C. */
typedef int (*filter_call)(void *filter, const idra_image *img);
static int call_gray_saturation(void *f, const idra_image *img) {
  return idra_logpolar_gray_saturation(f, img, out_a, out_b);
}
static int call_spectrum(void *f, const idra_image *img) { return idra_logpolar_spectrum(f, img, out_a); }
static int call_blurred(void *f, const idra_image *img) { return idra_logpolar_blurred(f, img, out_a); }

static uint64_t per_frame(void *filter, filter_call call) {
  replay_world w;
  replay_world_make(&w, 'C', 3);
  uint64_t total = 0;
  for (int k = 0; k < FRAMES; k++) {
    replay_world_render(&w, 60 * k, 15 * k, frame);
    idra_image img = idra_image_packed(frame, REPLAY_W, REPLAY_H, IDRA_PIXEL_RGB8);
    uint64_t t0 = icount_now();
    if (call(filter, &img) != IDRA_OK) return 0;
    total += icount_now() - t0;
  }
  return total / FRAMES;
}

static uint64_t filters(filter_call spectrum) {
  idra_arena a;
  if (idra_arena_init(&a, arena_buf, sizeof arena_buf)) return 0;
  if (!spectrum) {
    static idra_logpolar lp;
    idra_logpolar_params p = idra_logpolar_default_params(REPLAY_W, REPLAY_H);
    return idra_logpolar_init(&lp, &p, &a) ? 0 : per_frame(&lp, call_gray_saturation);
  }
  static idra_lpspectrum sp;
  idra_lpspectrum_params p = idra_lpspectrum_default_params(REPLAY_W, REPLAY_H);
  p.channel = IDRA_SPECTRUM_MIN_RGB; /* nao_sim.ini [filter spectrum] */
  p.recentre = IDRA_C(30);
  p.size_rings = 24;
  p.size_inside = 18;
  p.affine_max = IDRA_ONE; /* the sub-pixel centroid */
  return idra_lpspectrum_init(&sp, &p, &a) ? 0 : per_frame(&sp, spectrum);
}

static uint64_t ica_project(void) {
  idra_ica_params p;
  idra_ica_params_default(&p, 1024, 2000);
  idra_ica_model m;
  idra_arena a;
  if (idra_arena_init(&a, arena_buf, sizeof arena_buf) || idra_ica_model_init(&m, &p, &a)) return 0;
  m.n_components = m.capacity; /* zero rows: the cost is the same as trained ones' */
  for (int j = 0; j < 1024; j++) out_a[j] = (idra_s)(j * 37 % 65536);
  uint64_t t0 = icount_now();
  if (idra_ica_project(&m, out_a, out_b) != IDRA_OK) return 0;
  return icount_now() - t0;
}

int main(void) {
  printf("{\"kmeans_update\": %lu, \"gray_saturation\": %lu, \"spectrum\": %lu, \"blurred\": %lu, \"ica_project\": %lu}\n",
         (unsigned long)kmeans_update(), (unsigned long)filters(NULL), (unsigned long)filters(call_spectrum),
         (unsigned long)filters(call_blurred), (unsigned long)ica_project());
  return 0;
}
