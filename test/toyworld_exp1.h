/* Experiment-1 toy world (test-only): the scene of config/scenes/exp1.ini
 * seen by the head of config/robots/nao_sim.ini, rendered without ODE or
 * OSMesa, in the simulator's geometry so results compare (DESIGN.md §6):
 *   - a flat wall at TOY_WALL_DISTANCE (1.5 m) in front of the torso; the
 *     board (7.06 x 4.90 m, centred 0.19 m up, at the camera's height) and
 *     its shapes (0.44 m) are exp1.ini's board A (black circle, square, star,
 *     triangle, cross in a zig-zag row) and board B (red, green, blue stars),
 *     in metres; around the board the wall is the scene's grey (128);
 *   - the camera is the simulator's CameraTop on the NAO head chain
 *     (sim_nao_camera_pose: neck offset, camera offset and its 1.2 deg tilt),
 *     a pin-hole of 60.9 x 47.6 deg at 160 x 120;
 *   - a view is the wall seen through that camera: every pixel's ray is
 *     intersected with the wall (a plane-to-plane homography, one division
 *     per pixel) and reads the board, which is rendered once (4 x 4
 *     supersampled) at f / 1.5 m = 90.7 px per metre, i.e. one board pixel
 *     per camera pixel at the view centre when looking straight ahead
 *     (640 x 444 px). Nearest board pixel, no filtering;
 *   - "at the fovea": a shape's centre projected into the image within 1/6
 *     of the view width of the image centre (as idra-report computes it);
 *   - the gaze box is nao_sim.ini's [behavior gaze]: yaw +-1.1 rad, pitch
 *     -0.6 (up) .. 0.5 (down).
 * Board coordinates (board px): origin at the board centre, x to the right,
 * y up. Shapes come from sim/shapes (the simulator draws the same outlines). */
#ifndef IDRA_TEST_TOYWORLD_EXP1_H
#define IDRA_TEST_TOYWORLD_EXP1_H

#include <stdint.h>

#include "shapes.h"

#define TOY_VIEW_W 160
#define TOY_VIEW_H 120
#define TOY_WALL_DISTANCE 1.5 /* m, exp1.ini wall_distance */
#define TOY_BOARD_W_M 7.06    /* m, exp1.ini board size: 4 view widths */
#define TOY_BOARD_H_M 4.90    /* m: 3.7 view heights */
#define TOY_BOARD_CY_M 0.19   /* m, board centre height on the wall (the camera's height) */
#define TOY_SHAPE_M 0.44      /* m, shape size: 1/3 of the view height */
#define TOY_WALL_GREY 128     /* exp1.ini background */
#define TOY_YAW_MIN (-1.1)    /* rad, nao_sim.ini [behavior gaze] */
#define TOY_YAW_MAX 1.1
#define TOY_PITCH_MIN (-0.6)
#define TOY_PITCH_MAX 0.5
#define TOY_FOVEA_RADIUS (TOY_VIEW_W / 6.0) /* image px, DESIGN.md §6 "at the fovea" */
#define TOY_MAX_SHAPES 8

typedef enum toy_board_kind {
  TOY_BOARD_A = 0, /* black circle, square, star, triangle, cross */
  TOY_BOARD_B = 1, /* red, green, blue stars */
} toy_board_kind;

typedef struct toy_world {
  toy_board_kind kind;
  sim_shape shapes[TOY_MAX_SHAPES]; /* board coordinates, px */
  int count;
  double f;                /* camera focal length, px per unit of tan (sim_camera_fx) */
  double px_per_m;         /* board px per metre on the wall: f / TOY_WALL_DISTANCE */
  int canvas_w, canvas_h;  /* the board, px */
  uint8_t *canvas;         /* RGB, rendered at init (malloc'd) */
} toy_world;

/* Builds board A or B and renders it. Returns 0, or -1 if out of memory. */
int toy_world_init(toy_world *w, toy_board_kind kind);
void toy_world_free(toy_world *w);

/* Where the camera's optical axis meets the wall (board px) for head angles (rad). */
void toy_world_view_centre(const toy_world *w, double yaw, double pitch, double *bx, double *by);

/* Renders the TOY_VIEW_W x TOY_VIEW_H packed RGB view for head angles (rad). */
void toy_world_render(const toy_world *w, double yaw, double pitch, uint8_t *rgb);

/* Index of the shape whose projected centre lies within TOY_FOVEA_RADIUS of
 * the image centre, or -1 (geometry only, no rendering). */
int toy_world_fovea_shape(const toy_world *w, double yaw, double pitch);

/* Head angles whose optical axis meets the wall at board point (bx, by)
 * (Newton iterations on toy_world_view_centre; not clamped to the gaze box). */
void toy_world_look_at(const toy_world *w, double bx, double by, double *yaw, double *pitch);

#endif
