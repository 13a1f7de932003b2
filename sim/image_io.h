/* PNG/JPEG files through OpenCV (C++ behind a C interface; OpenCV 4 has no
 * C API). Images are RGB8, rows top-down, tightly packed. */
#ifndef IDRA_SIM_IMAGE_IO_H
#define IDRA_SIM_IMAGE_IO_H

#include <stdint.h>

#ifdef __cplusplus
extern "C" {
#endif

/* Reads an image file as RGB8 into a malloc'd buffer (*rgb, free() it).
 * Returns 0, or -1 if it cannot be read or is larger than 8192 x 8192. */
int sim_image_read(const char *path, uint8_t **rgb, int *width, int *height);

/* Writes RGB8 pixels as a PNG (or whatever the extension says). Returns 0 or -1. */
int sim_image_write(const char *path, const uint8_t *rgb, int width, int height);

#ifdef __cplusplus
}
#endif
#endif
