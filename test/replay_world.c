#include "replay_world.h"

#include <string.h>

/* A small LCG of its own: the layout must not depend on the library. */
static uint32_t next(uint32_t *s) {
  *s = *s * 1664525u + 1013904223u;
  return *s >> 8;
}

void replay_world_make(replay_world *w, char board, uint32_t seed) {
  static const uint8_t saturated[4][3] = {{230, 20, 20}, {20, 200, 30}, {30, 40, 230}, {230, 210, 10}};
  uint32_t s = seed * 2654435761u + (uint32_t)board;
  for (int i = 0; i < REPLAY_SHAPES; i++) {
    replay_shape *p = &w->shapes[i];
    /* one shape per cell of a 7 x 2 grid, jittered: shapes do not overlap */
    p->x = (int16_t)(46 + (i % 7) * 91 + (int)(next(&s) % 21) - 10);
    p->y = (int16_t)(60 + (i / 7) * 120 + (int)(next(&s) % 41) - 20);
    if (board == 'B' || (board == 'C' && i % 3 == 0)) {
      p->kind = REPLAY_STAR;
      memcpy(p->rgb, saturated[next(&s) % 4], 3);
    } else {
      p->kind = (uint8_t)(next(&s) % 3);
      memset(p->rgb, 10 + (int)(next(&s) % 30), 3);
    }
  }
}

void replay_window(idra_s yaw, idra_s pitch, idra_s yaw_min, idra_s yaw_max, idra_s pitch_min, idra_s pitch_max,
                   int *x0, int *y0) {
  /* Proportional, in the library's scalar (bit-exact in the fixed build). */
  idra_s fx = idra_div(idra_sub(yaw, yaw_min), idra_sub(yaw_max, yaw_min));
  idra_s fy = idra_div(idra_sub(pitch_max, pitch), idra_sub(pitch_max, pitch_min)); /* pitch up: higher rows */
  int x = idra_to_int(idra_mul(fx, idra_from_int(REPLAY_PANO_W - REPLAY_W)));
  int y = idra_to_int(idra_mul(fy, idra_from_int(REPLAY_PANO_H - REPLAY_H)));
  *x0 = x < 0 ? 0 : x > REPLAY_PANO_W - REPLAY_W ? REPLAY_PANO_W - REPLAY_W : x;
  *y0 = y < 0 ? 0 : y > REPLAY_PANO_H - REPLAY_H ? REPLAY_PANO_H - REPLAY_H : y;
}

/* Whether (dx, dy) from a shape's centre is inside it (radius 20 px). */
static int inside(replay_kind kind, int dx, int dy) {
  int ax = dx < 0 ? -dx : dx, ay = dy < 0 ? -dy : dy;
  switch (kind) {
  case REPLAY_SQUARE:
    return ax <= 17 && ay <= 17;
  case REPLAY_DISC:
    return ax * ax + ay * ay <= 400;
  case REPLAY_DIAMOND:
    return ax + ay <= 20;
  case REPLAY_STAR: /* a plus over a diamond: eight points */
  default:
    return ax + ay <= 12 || (ax <= 4 && ay <= 20) || (ay <= 4 && ax <= 20);
  }
}

void replay_rgb565_pack(const uint8_t *rgb, uint8_t *out) {
  const uint32_t v = (uint32_t)(rgb[0] >> 3) << 11 | (uint32_t)(rgb[1] >> 2) << 5 | (uint32_t)(rgb[2] >> 3);
  out[0] = (uint8_t)v, out[1] = (uint8_t)(v >> 8);
}

/* One pixel in the output's format: RGB8 as is, or packed to RGB565. */
static void put(uint8_t *out, int i, const uint8_t *rgb, int is565) {
  if (is565)
    replay_rgb565_pack(rgb, out + 2 * i);
  else
    memcpy(out + 3 * i, rgb, 3);
}

static void render(const replay_world *w, int x0, int y0, uint8_t *out, int is565) {
  for (int y = 0; y < REPLAY_H; y++)
    for (int x = 0; x < REPLAY_W; x++) {
      int v = 196 + (((x0 + x) * 7 + (y0 + y) * 13) & 15); /* a faint texture, no saturation */
      const uint8_t bg[3] = {(uint8_t)v, (uint8_t)v, (uint8_t)(v - 6)};
      put(out, y * REPLAY_W + x, bg, is565);
    }
  for (int i = 0; i < REPLAY_SHAPES; i++) {
    const replay_shape *s = &w->shapes[i];
    int cx = s->x - x0, cy = s->y - y0;
    if (cx < -20 || cx >= REPLAY_W + 20 || cy < -20 || cy >= REPLAY_H + 20) continue;
    for (int y = cy - 20; y <= cy + 20; y++) {
      if (y < 0 || y >= REPLAY_H) continue;
      for (int x = cx - 20; x <= cx + 20; x++)
        if (x >= 0 && x < REPLAY_W && inside((replay_kind)s->kind, x - cx, y - cy)) put(out, y * REPLAY_W + x, s->rgb, is565);
    }
  }
}

void replay_world_render(const replay_world *w, int x0, int y0, uint8_t *rgb) { render(w, x0, y0, rgb, 0); }

void replay_world_render_rgb565(const replay_world *w, int x0, int y0, uint8_t *rgb565) { render(w, x0, y0, rgb565, 1); }
