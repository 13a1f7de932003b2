/* The filter's map of a camera frame as the first module sees it, computed
 * by the library's own filters (idra/filters.h) for the viewer: log-polar
 * gray or saturation (rings x wedges) or the log-polar spectrum (rings x
 * harmonics). */
#ifndef IDRA_VIEW_FILTER_H
#define IDRA_VIEW_FILTER_H
#include <stdint.h>

#include "idra/filters.h"

#ifdef __cplusplus
extern "C" {
#endif

typedef struct view_filter_spec {
  int kind;                      /* IDRA_FILTER_LOGPOLAR_GRAY, _SATURATION or _SPECTRUM; -1 = none */
  idra_lpspectrum_params params; /* geometry (and the spectrum's fields); size 0: the frame's, defaults */
  int defaults;                  /* params are the library's defaults for the frame size */
} view_filter_spec;

typedef struct view_filter {
  view_filter_spec spec;
  int ready, width, height;      /* built for frames of this size */
  uint8_t *arena_buf;
  idra_logpolar lp;
  idra_lpspectrum sp;
  idra_s *out;
  int rows, cols;                /* the map's shape */
  float *values;                 /* rows x cols */
  float r_outer;                 /* pixels: the fovea's radius in the frame */
  char name[48];
} view_filter;

/* Computes the map of an RGB frame; builds the filter on the first frame of
 * a size. 0, or -1 (the map is then empty). */
int view_filter_frame(view_filter *f, const uint8_t *rgb, int width, int height);
void view_filter_free(view_filter *f);

#ifdef __cplusplus
}
#endif
#endif
