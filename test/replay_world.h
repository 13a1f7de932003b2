/* A deterministic world for replays on every platform (x86-64, aarch64,
 * the emulated Cortex-M4): a 640 x 240 panorama of 40-pixel shapes on a
 * textured light background, seen through a 160 x 120 RGB8 window placed by
 * the head's yaw and pitch targets. Integer arithmetic only (no libm, no
 * doubles), so a frame is the same bytes wherever it is drawn; no panorama
 * buffer (a frame is drawn from the shape list), so a board needs only the
 * frame. Boards as in experiment 1 (thesis §5.1): A = black shapes of three
 * kinds, B = saturated stars; C mixes them (experiment 2's view). */
#ifndef IDRA_TEST_REPLAY_WORLD_H
#define IDRA_TEST_REPLAY_WORLD_H

#include <stdint.h>

#include "idra/scalar.h"

enum { REPLAY_W = 160, REPLAY_H = 120, REPLAY_PANO_W = 640, REPLAY_PANO_H = 240, REPLAY_SHAPES = 14 };

typedef enum replay_kind { REPLAY_SQUARE = 0, REPLAY_DISC = 1, REPLAY_DIAMOND = 2, REPLAY_STAR = 3 } replay_kind;

typedef struct replay_shape {
  int16_t x, y;      /* centre in the panorama, px */
  uint8_t kind;      /* replay_kind */
  uint8_t rgb[3];
} replay_shape;

typedef struct replay_world {
  replay_shape shapes[REPLAY_SHAPES];
} replay_world;

/* Board 'A' (black squares, discs, diamonds), 'B' (saturated stars) or 'C'
 * (A with every third shape a saturated star), laid out from seed. */
void replay_world_make(replay_world *w, char board, uint32_t seed);

/* The window's top-left corner for head targets (rad) in the box
 * [yaw_min, yaw_max] x [pitch_min, pitch_max]: the box spans the panorama. */
void replay_window(idra_s yaw, idra_s pitch, idra_s yaw_min, idra_s yaw_max, idra_s pitch_min, idra_s pitch_max,
                   int *x0, int *y0);

/* Draws the window at (x0, y0) into rgb[REPLAY_W * REPLAY_H * 3]. */
void replay_world_render(const replay_world *w, int x0, int y0, uint8_t *rgb);

/* The same window as RGB565 (idra/filters.h's IDRA_PIXEL_RGB565), what a
 * camera's DMA would write, into rgb565[REPLAY_W * REPLAY_H * 2]: each pixel
 * of replay_world_render's frame packed by replay_rgb565_pack. */
void replay_world_render_rgb565(const replay_world *w, int x0, int y0, uint8_t *rgb565);

/* One RGB8 pixel as a little-endian RGB565 word (the channels' top bits). */
void replay_rgb565_pack(const uint8_t *rgb, uint8_t *out);

#endif
