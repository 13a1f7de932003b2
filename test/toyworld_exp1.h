/* Experiment-1 toy world (test-only): a board of shapes on a wall, seen by a
 * 160 x 120 camera whose head turns by HeadYaw / HeadPitch, rendered without
 * ODE or OSMesa. Geometry of ../shared/DESIGN.md §6:
 *   - the camera is CameraTop (60.9 deg horizontal field of view), so one
 *     board pixel is one camera pixel at the view centre: f = 80 / tan(30.45 deg)
 *     = 136.1 px per radian (sim_camera_fx);
 *   - the board is 4 view widths x 3.7 view heights (640 x 444 px), shapes
 *     are 1/3 of the view height (40 px, sim/shapes size convention);
 *   - board A: black circle, square, cross, triangle and star; board B: a red,
 *     a green and a blue star (saturated, S ~ 0.9);
 *   - gaze-to-board mapping: the view centre sits at board point
 *     (-f yaw, -f pitch) (board x to the right, y up, origin at the board
 *     centre; yaw > 0 turns left, pitch > 0 looks down, as NAO). The mapping is
 *     linear in the angles, as if the board were wrapped around the head, so a
 *     step of the gaze walk moves the view by the same number of pixels
 *     anywhere on the board and the box of idra_gaze is exactly "the view
 *     centre stays on the board". The view is a crop of the board rendered
 *     once (4 x 4 supersampled), at the nearest whole pixel: no perspective;
 *   - around the board the wall has the board's colour (white), so a view at
 *     the board's edge shows no spurious edge.
 * Shapes come from sim/shapes (the simulator draws the same outlines). */
#ifndef IDRA_TEST_TOYWORLD_EXP1_H
#define IDRA_TEST_TOYWORLD_EXP1_H

#include <stdint.h>

#include "shapes.h"

#define TOY_VIEW_W 160
#define TOY_VIEW_H 120
#define TOY_BOARD_W 640 /* 4 view widths */
#define TOY_BOARD_H 444 /* 3.7 view heights */
#define TOY_SHAPE_SIZE 40.0
#define TOY_FOVEA_RADIUS (TOY_VIEW_W / 6.0) /* DESIGN.md §6 "at the fovea" */
#define TOY_MAX_SHAPES 8

typedef enum toy_board_kind {
  TOY_BOARD_A = 0, /* black circle, square, cross, triangle, star */
  TOY_BOARD_B = 1, /* red, green, blue stars */
} toy_board_kind;

typedef struct toy_world {
  toy_board_kind kind;
  sim_shape shapes[TOY_MAX_SHAPES]; /* board coordinates, px */
  int count;
  double f;                /* px per radian */
  int canvas_w, canvas_h;  /* the board plus half a view of wall on each side */
  uint8_t *canvas;         /* RGB, rendered at init (malloc'd) */
} toy_world;

/* Builds board A or B and renders it. Returns 0, or -1 if out of memory. */
int toy_world_init(toy_world *w, toy_board_kind kind);
void toy_world_free(toy_world *w);

/* Largest |yaw| and |pitch| (rad) that keep the view centre on the board. */
void toy_world_gaze_limits(const toy_world *w, double *yaw_max, double *pitch_max);

/* The view centre on the board (board px) for head angles (rad). */
void toy_world_view_centre(const toy_world *w, double yaw, double pitch, double *bx, double *by);

/* Renders the TOY_VIEW_W x TOY_VIEW_H packed RGB view for head angles (rad). */
void toy_world_render(const toy_world *w, double yaw, double pitch, uint8_t *rgb);

/* Index of the shape whose centre lies within TOY_FOVEA_RADIUS of the view
 * centre, or -1 (geometry only, no rendering). */
int toy_world_fovea_shape(const toy_world *w, double yaw, double pitch);

/* Head angles that put the view centre on board point (bx, by). */
void toy_world_look_at(const toy_world *w, double bx, double by, double *yaw, double *pitch);

#endif
