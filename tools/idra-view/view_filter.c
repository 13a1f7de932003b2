#include "view_filter.h"

#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "idra/arena.h"

void view_filter_free(view_filter *f) {
  free(f->arena_buf);
  free(f->out);
  free(f->values);
  f->arena_buf = NULL, f->out = NULL, f->values = NULL;
  f->ready = 0;
}

/* Builds the filter for frames of width x height. */
static int build(view_filter *f, int width, int height) {
  view_filter_free(f);
  idra_lpspectrum_params p = f->spec.params;
  if (f->spec.defaults) p = idra_lpspectrum_default_params((uint16_t)width, (uint16_t)height);
  if (p.geometry.width != width || p.geometry.height != height) return -1; /* the robot's filter is for another size */
  int spectrum = f->spec.kind == IDRA_FILTER_LOGPOLAR_SPECTRUM;
  size_t bytes = spectrum ? idra_lpspectrum_bytes(&p) : idra_logpolar_bytes(&p.geometry);
  if (!bytes || !(f->arena_buf = malloc(bytes + 64))) return -1;
  idra_arena a;
  if (idra_arena_init(&a, f->arena_buf, bytes + 64) != IDRA_OK) return -1;
  size_t len;
  if (spectrum) {
    if (idra_lpspectrum_init(&f->sp, &p, &a) != IDRA_OK) return -1;
    len = idra_lpspectrum_len(&f->sp);
    f->cols = p.harmonics - p.skip_low;
    f->rows = (int)(len / (size_t)f->cols);
  } else {
    if (idra_logpolar_init(&f->lp, &p.geometry, &a) != IDRA_OK) return -1;
    len = idra_logpolar_len(&f->lp);
    f->rows = p.geometry.rings, f->cols = p.geometry.wedges;
  }
  f->out = malloc(len * sizeof *f->out);
  f->values = malloc(len * sizeof *f->values);
  if (!f->out || !f->values) return -1;
  f->r_outer = (float)idra_to_double(p.geometry.r_outer);
  snprintf(f->name, sizeof f->name, "%s %dx%d",
           spectrum ? "logpolar_spectrum" : f->spec.kind == IDRA_FILTER_LOGPOLAR_SATURATION ? "logpolar_saturation"
                                                                                            : "logpolar_gray",
           f->rows, f->cols);
  f->width = width, f->height = height, f->ready = 1;
  return 0;
}

int view_filter_frame(view_filter *f, const uint8_t *rgb, int width, int height) {
  if (f->spec.kind < 0) return -1;
  if ((!f->ready || f->width != width || f->height != height) && build(f, width, height)) {
    view_filter_free(f);
    return -1;
  }
  idra_image img = idra_image_packed(rgb, (uint16_t)width, (uint16_t)height, IDRA_PIXEL_RGB8);
  int rc = f->spec.kind == IDRA_FILTER_LOGPOLAR_SPECTRUM ? idra_logpolar_spectrum(&f->sp, &img, f->out)
           : f->spec.kind == IDRA_FILTER_LOGPOLAR_SATURATION ? idra_logpolar_saturation(&f->lp, &img, f->out)
                                                             : idra_logpolar_gray(&f->lp, &img, f->out);
  if (rc != IDRA_OK) return -1;
  for (int i = 0; i < f->rows * f->cols; i++) f->values[i] = (float)idra_to_double(f->out[i]);
  return 0;
}
