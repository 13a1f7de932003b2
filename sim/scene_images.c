#include "scene_images.h"

#include "image_io.h"
#include "ini_doc.h"

int sim_scene_load_images(sim_scene *sc, FILE *errors) {
  ini_errors errs = {0};
  for (int b = 0; b < sc->n_boards; b++) {
    sim_board *bd = &sc->boards[b];
    if (!bd->image_path[0]) continue;
    if (sim_image_read(bd->image_path, &bd->image, &bd->image_width, &bd->image_height)) {
      /* The section as the scene file wrote it, for the usual diagnostic. */
      const ini_section where = {.kind = "board", .name = bd->name};
      ini_errorf(&errs, sc->path, bd->image_line, &where, "image", "cannot read image '%s'", bd->image_path);
    }
  }
  int n = (int)errs.count;
  if (errors) ini_errors_print(&errs, errors);
  ini_errors_free(&errs);
  if (n) sim_scene_free(sc);
  return n;
}
