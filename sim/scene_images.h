/* The pixels of a scene's image boards, read by the simulator after the scene
 * library has parsed the file (sim/scene.h records only the paths, so that
 * reading a scene needs no OpenCV). */
#ifndef IDRA_SIM_SCENE_IMAGES_H
#define IDRA_SIM_SCENE_IMAGES_H

#include <stdio.h>

#include "scene.h"

/* Reads every board's image_path into its image (RGB8, owned by the scene,
 * freed by sim_scene_free). Each file that cannot be read goes to errors (if
 * not NULL) as "path:line: [board NAME] image: cannot read image 'FILE'".
 * Returns the number of errors (0 = all read; otherwise the scene is freed
 * already, like a failed sim_scene_load). */
int sim_scene_load_images(sim_scene *scene, FILE *errors);

#endif
