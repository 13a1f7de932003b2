/* Experiment-1 toy world (test-only): one board of a scene (config/scenes)
 * seen by the head of config/robots/nao_sim.ini, rendered without ODE or
 * OSMesa, in the simulator's geometry so results compare (DESIGN.md §6):
 *   - a flat wall at the scene's wall_distance in front of the torso,
 *     painted in the scene's background colour; on it the board (its size,
 *     centre and colour, in metres in wall coordinates as sim/render.c draws
 *     it) and its shapes (kind, colour, size, rotation; centres relative to
 *     the board centre, y up, rotation counter-clockwise, sim/shapes);
 *   - toy_world_init gives the thesis's scene, config/scenes/exp1.ini, from
 *     a copy built in (no scene library needed): board A (black circle,
 *     square, star, triangle, cross in a zig-zag row, 0.44 m, on a 7.06 x
 *     4.90 m white board centred 0.19 m up, at the camera's height) or board
 *     B (red, green, blue stars), grey (128) wall at 1.5 m;
 *   - the camera is the simulator's CameraTop on the NAO head chain
 *     (sim_nao_camera_pose: neck offset, camera offset and its 1.2 deg tilt),
 *     a pin-hole of 60.9 x 47.6 deg at 160 x 120;
 *   - a view is the wall seen through that camera: every pixel's ray is
 *     intersected with the wall (a plane-to-plane homography, one division
 *     per pixel) and reads the board, which is rendered once (4 x 4
 *     supersampled) at f / wall distance px per metre (90.7 at 1.5 m), i.e.
 *     one board pixel per camera pixel at the view centre when looking
 *     straight ahead (exp1.ini: 640 x 444 px). Nearest board pixel, no
 *     filtering; blocks of the view that fall on one colour are filled
 *     without the per-pixel arithmetic, with the same result (toyworld_exp1.c);
 *   - "at the fovea": a shape's centre projected into the image within 1/6
 *     of the view width of the image centre (as idra-report computes it);
 *   - the gaze box is nao_sim.ini's [behavior gaze]: yaw +-1.1 rad, pitch
 *     -0.6 (up) .. 0.5 (down).
 * Board coordinates (board px): origin at the board centre, x to the right,
 * y up. */
#ifndef IDRA_TEST_TOYWORLD_EXP1_H
#define IDRA_TEST_TOYWORLD_EXP1_H

#include <stdint.h>

#include "scene.h" /* the sim_scene struct only: no link to the scene library */
#include "shapes.h"

#define TOY_VIEW_W 160
#define TOY_VIEW_H 120
#define TOY_WALL_GREY 128     /* exp1.ini background */
#define TOY_YAW_MIN (-1.1)    /* rad, nao_sim.ini [behavior gaze] */
#define TOY_YAW_MAX 1.1
#define TOY_PITCH_MIN (-0.6)
#define TOY_PITCH_MAX 0.5
#define TOY_FOVEA_RADIUS (TOY_VIEW_W / 6.0) /* image px, DESIGN.md §6 "at the fovea" */
#define TOY_MAX_SHAPES SIM_SCENE_MAX_SHAPES /* any board of a scene */
#define TOY_TILE 4 /* canvas px per side of a tile of the one-colour map (rendering shortcut) */

typedef enum toy_board_kind {
  TOY_BOARD_A = 0, /* black circle, square, star, triangle, cross */
  TOY_BOARD_B = 1, /* red, green, blue stars */
} toy_board_kind;

typedef struct toy_world {
  sim_shape shapes[TOY_MAX_SHAPES]; /* board coordinates, px */
  int count;
  double wall_distance;    /* m */
  double board_cx, board_cy; /* board centre in wall coordinates, m */
  uint8_t background[3];   /* the wall around the board */
  double f;                /* camera focal length, px per unit of tan (sim_camera_fx) */
  double px_per_m;         /* board px per metre on the wall: f / wall_distance */
  int canvas_w, canvas_h;  /* the board, px */
  uint8_t *canvas;         /* RGB, rendered at init (malloc'd) */
  int tiles_w, tiles_h;    /* the canvas in TOY_TILE x TOY_TILE tiles */
  int32_t *tiles;          /* per tile: its colour (0xRRGGBB) when it has one, else -1 (malloc'd) */
} toy_world;

/* Builds board A or B of the thesis's scene (exp1.ini) and renders it.
 * Returns 0, or -1 if out of memory. */
int toy_world_init(toy_world *w, toy_board_kind kind);

/* Builds board index `board` of a loaded scene (sim_scene_board finds it by
 * name) and renders it. Returns 0, or -1 if the index is out of range, the
 * board is an image (not drawn here), the scene's camera is not TOY_VIEW_W x
 * TOY_VIEW_H, or memory runs out. */
int toy_world_from_scene(toy_world *w, const sim_scene *scene, int board);
void toy_world_free(toy_world *w);

/* 1 if x and y are the same world (wall, board, shapes and canvas), so that
 * they render the same views; else 0. */
int toy_world_equal(const toy_world *x, const toy_world *y);

/* Where the camera's optical axis meets the wall (board px) for head angles (rad). */
void toy_world_view_centre(const toy_world *w, double yaw, double pitch, double *bx, double *by);

/* Renders the TOY_VIEW_W x TOY_VIEW_H packed RGB view for head angles (rad). */
void toy_world_render(const toy_world *w, double yaw, double pitch, uint8_t *rgb);

/* The same view with every pixel by the per-pixel path (no one-colour
 * blocks): what toy_world_render must equal, for the tests of that shortcut. */
void toy_world_render_per_pixel(const toy_world *w, double yaw, double pitch, uint8_t *rgb);

/* Index of the shape whose projected centre lies within TOY_FOVEA_RADIUS of
 * the image centre, or -1 (geometry only, no rendering). */
int toy_world_fovea_shape(const toy_world *w, double yaw, double pitch);

/* Head angles whose optical axis meets the wall at board point (bx, by)
 * (Newton iterations on toy_world_view_centre; not clamped to the gaze box). */
void toy_world_look_at(const toy_world *w, double bx, double by, double *yaw, double *pitch);

#endif
