/* Board shapes of the scenes (DESIGN.md §6): star, triangle, square, circle,
 * cross and hexagon as vertex lists in board coordinates, a point-in-shape
 * test and a scanline-free point-sampling rasteriser into an RGB8 buffer.
 *
 * Pure C (libm only): no ODE, GL or LCM, so the simulator (which draws the
 * polygons with OpenGL) and the test-only toy worlds (which rasterise boards
 * in pixel units) share one definition of every shape.
 *
 * Board coordinates: x to the right, y up, as a viewer facing the board sees
 * it; any length unit (metres in the simulator, pixels in toy worlds).
 *
 * Size convention: `size` is the outer extent of the shape at rotation 0:
 *   circle   diameter;
 *   square   side (axis-aligned at rotation 0);
 *   cross    total width = total height (a plus sign, arms size/3 thick);
 *   star     diameter of the circle through its 5 tips (first tip straight
 *            up at rotation 0), inner radius 0.382 of the outer (regular
 *            pentagram outline, 10 vertices);
 *   triangle diameter of the circumscribed circle (equilateral, apex up);
 *   hexagon  diameter of the circumscribed circle (two vertices on the x axis).
 * Every shape is star-shaped around its centre, so a triangle fan from the
 * centre over sim_shape_polygon()'s vertices covers it exactly (that is how
 * the simulator draws it). Rotation is counter-clockwise in degrees. */
#ifndef IDRA_SIM_SHAPES_H
#define IDRA_SIM_SHAPES_H

#include <stdbool.h>
#include <stddef.h>
#include <stdint.h>

#ifdef __cplusplus
extern "C" {
#endif

/* Vertices of the circle polygon (the other kinds have 3..12). */
#ifndef SIM_SHAPE_CIRCLE_VERTICES
#define SIM_SHAPE_CIRCLE_VERTICES 64
#endif
/* Enough room for any kind's vertex list. */
#define SIM_SHAPE_MAX_VERTICES SIM_SHAPE_CIRCLE_VERTICES

/* Inner/outer radius ratio of the star: a regular pentagram's outline. */
#define SIM_STAR_INNER_RATIO 0.381966011250105

typedef enum sim_shape_kind {
  SIM_SHAPE_STAR = 0,
  SIM_SHAPE_TRIANGLE,
  SIM_SHAPE_SQUARE,
  SIM_SHAPE_CIRCLE,
  SIM_SHAPE_CROSS,
  SIM_SHAPE_HEXAGON,
  SIM_SHAPE_KIND_COUNT
} sim_shape_kind;

/* One shape on a board. */
typedef struct sim_shape {
  sim_shape_kind kind;
  double cx, cy;     /* centre in board coordinates */
  double size;       /* outer extent (see the size convention above), > 0 */
  double rotation;   /* degrees, counter-clockwise */
  uint8_t rgb[3];    /* fill colour */
} sim_shape;

/* An RGB8 image: row 0 at the top, 3 bytes per pixel, caller-owned memory. */
typedef struct sim_image {
  uint8_t *rgb;   /* width * height * 3 bytes (row stride = width * 3) */
  int width;      /* pixels, > 0 */
  int height;     /* pixels, > 0 */
} sim_image;

/* Where an image lies on the board: pixel (i, j) covers board x in
 * [x0 + i * pixel_size, x0 + (i + 1) * pixel_size) and y in
 * (y0 - (j + 1) * pixel_size, y0 - j * pixel_size]; (x0, y0) is the board
 * point at the top-left corner of the image. */
typedef struct sim_raster_view {
  double x0, y0;       /* board coordinates of the image's top-left corner */
  double pixel_size;   /* board units per pixel, > 0 */
  int supersample;     /* samples per pixel and axis (1 = pixel centre only; 1..8) */
} sim_raster_view;

/* Name of a kind ("star", ...) or NULL for an invalid kind. */
const char *sim_shape_kind_name(sim_shape_kind kind);

/* Looks a kind up by its name (case-sensitive). Returns false if unknown. */
bool sim_shape_kind_from_name(const char *name, sim_shape_kind *kind);

/* Writes the outline's vertices, counter-clockwise, as x0,y0,x1,y1,... into
 * xy (room for max_vertices pairs). Returns the vertex count, or 0 if the
 * shape is invalid or max_vertices is too small. */
size_t sim_shape_polygon(const sim_shape *shape, double *xy, size_t max_vertices);

/* True if board point (x, y) lies inside the shape (the circle is tested
 * exactly, the others against their polygon; boundary points may go either way). */
bool sim_shape_contains(const sim_shape *shape, double x, double y);

/* Radius of the circle around the centre that contains the whole shape. */
double sim_shape_radius(const sim_shape *shape);

/* Fills the whole image with one colour. */
void sim_image_fill(sim_image *image, const uint8_t rgb[3]);

/* Paints the shape into the image as seen through view: a pixel takes the
 * shape's colour blended by the share of its supersamples inside the shape
 * (supersample 1: all or nothing). Pixels away from the shape are not touched. */
void sim_raster_shape(sim_image *image, const sim_raster_view *view, const sim_shape *shape);

/* Paints an axis-aligned rectangle [x_min, x_max] x [y_min, y_max] (board
 * coordinates) in one colour, sampled like sim_raster_shape. */
void sim_raster_rect(sim_image *image, const sim_raster_view *view, double x_min, double y_min,
                     double x_max, double y_max, const uint8_t rgb[3]);

#ifdef __cplusplus
}
#endif
#endif
