/* A small polygon rasteriser for test frames (test-only): even-odd fill
 * with ss x ss supersampling per pixel, blended over what is there. */
#ifndef IDRA_TEST_RASTER_H
#define IDRA_TEST_RASTER_H

#include <stdint.h>

typedef struct raster_pt {
  double x, y; /* px, pixel centres at integers, y down */
} raster_pt;

/* Sets every pixel of a packed RGB frame to colour. */
void raster_fill(uint8_t *rgb, int width, int height, const uint8_t colour[3]);

/* Paints the polygon v[0..n) in colour: each pixel becomes
 * (1 - a) old + a colour with a the covered share of its ss x ss subsamples. */
void raster_polygon(uint8_t *rgb, int width, int height, const raster_pt *v, int n, const uint8_t colour[3], int ss);

/* Vertices of a regular polygon (points = n, inner = 1) or a star (points
 * tips, inner = inner/outer radius ratio; 2 * points vertices), centred at
 * (cx, cy), outer radius r, first tip at angle rot (rad, from +x towards +y).
 * Returns the vertex count written to v (room for 2 * points needed). */
int raster_star(raster_pt *v, int points, double inner, double cx, double cy, double r, double rot);

#endif
