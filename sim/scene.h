/* Scenes of idra-sim (the .ini files of config/scenes): the wall, its boards of shapes
 * or images, the ball in the right hand, the initial pose, the physics
 * settings and the phase schedule. The file format is documented in
 * config/scenes/README.md; sim_scene_load() reads it through tools/common's
 * ini_doc / ini_values and reports every error as "file:line: [section]
 * key: what is wrong", one per line.
 *
 * This is the scene library (idra_scene: C11, libm, inih; no ODE, OSMesa or
 * OpenCV), linked by idra-sim and by idra-report. It records the file of an
 * image board but does not decode it: the simulator does, with
 * sim_scene_load_images() (scene_images.h). */
#ifndef IDRA_SIM_SCENE_H
#define IDRA_SIM_SCENE_H

#include <stdbool.h>
#include <stdint.h>
#include <stdio.h>

#include "nao_kinematics.h"
#include "shapes.h"

#define SIM_SCENE_MAX_BOARDS 16
#define SIM_SCENE_MAX_SHAPES 64 /* per board */
#define SIM_SCENE_MAX_PHASES 64
#define SIM_SCENE_NAME_MAX 64
#define SIM_SCENE_PATH_MAX 1024

/* A board: a rectangle on the wall, with shapes on it or an image over it. */
typedef struct sim_board {
  char name[SIM_SCENE_NAME_MAX];
  double width, height;  /* m */
  double cx, cy;         /* centre in wall coordinates (m, sim_wall_to_torso) */
  uint8_t rgb[3];        /* colour where no shape is */
  int n_shapes;
  sim_shape shapes[SIM_SCENE_MAX_SHAPES]; /* centres relative to the board centre (m) */
  char image_path[SIM_SCENE_PATH_MAX]; /* image file (relative paths resolved against the scene's folder), "" = none */
  int image_line;        /* line of the image key in the scene file (for diagnostics) */
  uint8_t *image;        /* RGB8 rows top-down covering the board, or NULL (owned; set by sim_scene_load_images) */
  int image_width, image_height;
} sim_board;

/* From step from_step on, board `board` (index, -1 = none) hangs on the wall. */
typedef struct sim_phase {
  long from_step;
  int board;
} sim_phase;

/* Servo and movement execution settings ([physics]). */
typedef struct sim_physics {
  double dt;            /* ODE step (s), default 0.005 */
  double kp;            /* servo gain (1/s), default 10 */
  double effort;        /* hinge motor FMax (N m), default 5 */
  double settle_tol;    /* settled when every joint is this close to its target (rad), default 0.001 */
  double settle_limit;  /* longest settling after a movement (s), default 1.0 */
  double gravity;       /* m/s^2 downwards, default 9.81 */
} sim_physics;

typedef struct sim_scene {
  char path[512];                 /* the file it came from */
  uint8_t background[3];          /* the wall outside the boards, and everything else */
  double wall_distance;           /* m, plane x = wall_distance in the torso frame */
  int camera_width, camera_height;
  double initial[SIM_JOINT_COUNT]; /* initial joint angles (rad) */
  bool head_fixed;                /* head commands are refused (experiment 2) */
  bool ball;                      /* a ball is held in the right hand */
  uint8_t ball_rgb[3];
  double ball_radius;             /* m */
  double ball_mass;               /* kg, added to the forearm body */
  double ball_offset[3];          /* ball centre in the hand frame (m) */
  sim_physics physics;
  int n_boards;
  sim_board boards[SIM_SCENE_MAX_BOARDS];
  int n_phases;                   /* >= 1 after a successful load */
  sim_phase phases[SIM_SCENE_MAX_PHASES];
} sim_scene;

/* Loads path into *scene (zeroed first). Every problem goes to errors (if
 * not NULL) as one "path:line: [section] key: what is wrong" line, unknown
 * sections and keys included. Returns the number of errors (0 = loaded;
 * otherwise the scene is freed already). Board images are not read. */
int sim_scene_load(const char *path, sim_scene *scene, FILE *errors);

/* Frees what a loaded scene owns (board images). */
void sim_scene_free(sim_scene *scene);

/* Index of the phase in force at step (the last with from_step <= step). */
int sim_scene_phase_at(const sim_scene *scene, long step);

/* Index of the board called name, or -1. */
int sim_scene_board(const sim_scene *scene, const char *name);

#endif
