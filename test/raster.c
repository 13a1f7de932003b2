#include "raster.h"

#include <math.h>

#ifndef M_PI
#define M_PI 3.14159265358979323846
#endif

void raster_fill(uint8_t *rgb, int width, int height, const uint8_t colour[3]) {
  for (long i = 0; i < (long)width * height; i++)
    for (int c = 0; c < 3; c++) rgb[3 * i + c] = colour[c];
}

static int inside(const raster_pt *v, int n, double x, double y) {
  int in = 0;
  for (int i = 0, j = n - 1; i < n; j = i++)
    if ((v[i].y > y) != (v[j].y > y) && x < (v[j].x - v[i].x) * (y - v[i].y) / (v[j].y - v[i].y) + v[i].x) in = !in;
  return in;
}

void raster_polygon(uint8_t *rgb, int width, int height, const raster_pt *v, int n, const uint8_t colour[3], int ss) {
  double x0 = v[0].x, x1 = v[0].x, y0 = v[0].y, y1 = v[0].y;
  for (int i = 1; i < n; i++) {
    x0 = fmin(x0, v[i].x), x1 = fmax(x1, v[i].x);
    y0 = fmin(y0, v[i].y), y1 = fmax(y1, v[i].y);
  }
  int px0 = (int)floor(x0) - 1, px1 = (int)ceil(x1) + 1, py0 = (int)floor(y0) - 1, py1 = (int)ceil(y1) + 1;
  if (px0 < 0) px0 = 0;
  if (py0 < 0) py0 = 0;
  if (px1 > width - 1) px1 = width - 1;
  if (py1 > height - 1) py1 = height - 1;
  for (int y = py0; y <= py1; y++)
    for (int x = px0; x <= px1; x++) {
      int hits = 0;
      for (int sy = 0; sy < ss; sy++)
        for (int sx = 0; sx < ss; sx++)
          hits += inside(v, n, x - 0.5 + (sx + 0.5) / ss, y - 0.5 + (sy + 0.5) / ss);
      if (!hits) continue;
      double a = (double)hits / (ss * ss);
      uint8_t *p = rgb + 3 * ((long)y * width + x);
      for (int c = 0; c < 3; c++) p[c] = (uint8_t)lround((1 - a) * p[c] + a * colour[c]);
    }
}

int raster_star(raster_pt *v, int points, double inner, double cx, double cy, double r, double rot) {
  int n = inner >= 1 ? points : 2 * points;
  for (int k = 0; k < n; k++) {
    double a = rot + 2 * M_PI * k / n, rr = (inner >= 1 || k % 2 == 0) ? r : r * inner;
    v[k].x = cx + rr * cos(a);
    v[k].y = cy + rr * sin(a);
  }
  return n;
}
