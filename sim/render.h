/* CameraTop rendered offscreen with OSMesa (llvmpipe): the wall in the
 * scene's background colour, the current board (quad, shapes as triangle
 * fans over shapes.h outlines, or the board image as a texture), the right
 * arm as grey boxes and the ball, all unlit flat colours, through the
 * pin-hole model of nao_kinematics.h (glFrustum from the field of view).
 * The program must link -lOSMesa and not -lGL (NOTES.md: frames come out
 * all zero otherwise). */
#ifndef IDRA_SIM_RENDER_H
#define IDRA_SIM_RENDER_H

#include <stdint.h>

#include "nao_kinematics.h"
#include "scene.h"

typedef struct sim_renderer sim_renderer;

/* What one frame shows besides its pixels. */
typedef struct sim_frame_info {
  int ball_pixels;          /* pixels where the ball is visible (after occlusion) */
  double ball_centroid[2];  /* mean (u, v) of those pixels' centres, if any */
} sim_frame_info;

/* An offscreen context for width x height RGB8 frames; NULL on failure. */
sim_renderer *sim_renderer_create(int width, int height);
void sim_renderer_destroy(sim_renderer *renderer);

/* Renders the scene with board `board` (-1 = none) and the robot at joint
 * angles q. Returns the RGB8 frame (rows top-down, width * 3 bytes each),
 * owned by the renderer and valid until the next call; NULL on failure. */
const uint8_t *sim_renderer_draw(sim_renderer *renderer, const sim_scene *scene, int board,
                                 const double q[SIM_JOINT_COUNT], sim_frame_info *info);

#endif
