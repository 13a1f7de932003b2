#include "render.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

#include <GL/osmesa.h>
#include <GL/gl.h>

#ifndef M_PI
#define M_PI 3.14159265358979323846
#endif
#define SPHERE_SLICES 24
#define SPHERE_STACKS 16

struct sim_renderer {
  OSMesaContext ctx;
  int width, height;
  uint8_t *rgba; /* what OSMesa draws into (RGB contexts came out garbled on llvmpipe) */
  uint8_t *rgb;
  uint8_t *stencil;
  GLuint texture[SIM_SCENE_MAX_BOARDS];
  const uint8_t *texture_src[SIM_SCENE_MAX_BOARDS]; /* the image each texture holds */
  double sphere[SPHERE_STACKS + 1][SPHERE_SLICES + 1][3];
};

sim_renderer *sim_renderer_create(int width, int height) {
  if (width <= 0 || height <= 0 || width > 4096 || height > 4096) return NULL;
  sim_renderer *r = calloc(1, sizeof *r);
  if (!r) return NULL;
  r->width = width, r->height = height;
  r->rgba = malloc((size_t)width * height * 4);
  r->rgb = malloc((size_t)width * height * 3);
  r->stencil = malloc((size_t)width * height);
  r->ctx = OSMesaCreateContextExt(OSMESA_RGBA, 24, 8, 0, NULL);
  if (!r->rgba || !r->rgb || !r->stencil || !r->ctx) {
    sim_renderer_destroy(r);
    return NULL;
  }
  for (int i = 0; i <= SPHERE_STACKS; i++) {
    double th = M_PI * i / SPHERE_STACKS;
    for (int k = 0; k <= SPHERE_SLICES; k++) {
      double ph = 2 * M_PI * k / SPHERE_SLICES;
      r->sphere[i][k][0] = sin(th) * cos(ph), r->sphere[i][k][1] = sin(th) * sin(ph), r->sphere[i][k][2] = cos(th);
    }
  }
  return r;
}

void sim_renderer_destroy(sim_renderer *r) {
  if (!r) return;
  if (r->ctx) OSMesaDestroyContext(r->ctx);
  free(r->rgba);
  free(r->rgb);
  free(r->stencil);
  free(r);
}

/* GL column-major matrix of a pose (frame -> torso). */
static void pose_matrix(const sim_pose *p, GLdouble m[16]) {
  for (int c = 0; c < 3; c++) {
    for (int row = 0; row < 3; row++) m[4 * c + row] = p->r[row][c];
    m[4 * c + 3] = 0;
  }
  for (int row = 0; row < 3; row++) m[12 + row] = p->p[row];
  m[15] = 1;
}

/* World (torso) -> GL eye: x_c = R^T (x - p), then eye = (-y_c, z_c, -x_c). */
static void view_matrix(const sim_pose *cam, GLdouble m[16]) {
  double rows[3][3];
  for (int i = 0; i < 3; i++) {
    rows[0][i] = -cam->r[i][1];
    rows[1][i] = cam->r[i][2];
    rows[2][i] = -cam->r[i][0];
  }
  for (int row = 0; row < 3; row++) {
    double t = 0;
    for (int c = 0; c < 3; c++) {
      m[4 * c + row] = rows[row][c];
      t -= rows[row][c] * cam->p[c];
    }
    m[12 + row] = t;
    m[4 * row + 3] = 0;
  }
  m[15] = 1;
}

static void wall_vertex(const sim_scene *sc, double wx, double wy) {
  double p[3];
  sim_wall_to_torso(sc->wall_distance, wx, wy, p);
  glVertex3d(p[0], p[1], p[2]);
}

static void draw_board(sim_renderer *r, const sim_scene *sc, int b) {
  const sim_board *bd = &sc->boards[b];
  double x0 = bd->cx - bd->width / 2, x1 = bd->cx + bd->width / 2;
  double y0 = bd->cy - bd->height / 2, y1 = bd->cy + bd->height / 2;
  if (bd->image) {
    if (!r->texture[b] || r->texture_src[b] != bd->image) {
      if (!r->texture[b]) glGenTextures(1, &r->texture[b]);
      glBindTexture(GL_TEXTURE_2D, r->texture[b]);
      glPixelStorei(GL_UNPACK_ALIGNMENT, 1);
      glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MIN_FILTER, GL_LINEAR_MIPMAP_LINEAR);
      glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MAG_FILTER, GL_LINEAR);
      glTexParameteri(GL_TEXTURE_2D, GL_GENERATE_MIPMAP, GL_TRUE);
      glTexImage2D(GL_TEXTURE_2D, 0, GL_RGB, bd->image_width, bd->image_height, 0, GL_RGB, GL_UNSIGNED_BYTE, bd->image);
      r->texture_src[b] = bd->image;
    }
    glEnable(GL_TEXTURE_2D);
    glBindTexture(GL_TEXTURE_2D, r->texture[b]);
    glColor3ub(255, 255, 255);
    glBegin(GL_QUADS); /* image row 0 is the top of the board */
    glTexCoord2d(0, 1), wall_vertex(sc, x0, y0);
    glTexCoord2d(1, 1), wall_vertex(sc, x1, y0);
    glTexCoord2d(1, 0), wall_vertex(sc, x1, y1);
    glTexCoord2d(0, 0), wall_vertex(sc, x0, y1);
    glEnd();
    glDisable(GL_TEXTURE_2D);
    return;
  }
  glColor3ub(bd->rgb[0], bd->rgb[1], bd->rgb[2]);
  glBegin(GL_QUADS);
  wall_vertex(sc, x0, y0), wall_vertex(sc, x1, y0), wall_vertex(sc, x1, y1), wall_vertex(sc, x0, y1);
  glEnd();
  double xy[2 * SIM_SHAPE_MAX_VERTICES];
  for (int i = 0; i < bd->n_shapes; i++) {
    const sim_shape *s = &bd->shapes[i];
    size_t n = sim_shape_polygon(s, xy, SIM_SHAPE_MAX_VERTICES);
    if (!n) continue;
    glColor3ub(s->rgb[0], s->rgb[1], s->rgb[2]);
    glBegin(GL_TRIANGLE_FAN);
    wall_vertex(sc, bd->cx + s->cx, bd->cy + s->cy);
    for (size_t k = 0; k <= n; k++) wall_vertex(sc, bd->cx + xy[2 * (k % n)], bd->cy + xy[2 * (k % n) + 1]);
    glEnd();
  }
}

/* Box [x0, x1] x [-hy, hy] x [-hz, hz] in the current frame. */
static void draw_box(double x0, double x1, double hy, double hz) {
  const double v[8][3] = {{x0, -hy, -hz}, {x1, -hy, -hz}, {x1, hy, -hz}, {x0, hy, -hz},
                          {x0, -hy, hz},  {x1, -hy, hz},  {x1, hy, hz},  {x0, hy, hz}};
  static const int faces[6][4] = {{0, 1, 2, 3}, {4, 5, 6, 7}, {0, 1, 5, 4}, {2, 3, 7, 6}, {1, 2, 6, 5}, {0, 3, 7, 4}};
  glBegin(GL_QUADS);
  for (int f = 0; f < 6; f++)
    for (int k = 0; k < 4; k++) glVertex3dv(v[faces[f][k]]);
  glEnd();
}

static void draw_sphere(const sim_renderer *r, const double c[3], double rad) {
  for (int i = 0; i < SPHERE_STACKS; i++) {
    glBegin(GL_QUAD_STRIP);
    for (int k = 0; k <= SPHERE_SLICES; k++) {
      for (int d = 0; d < 2; d++) {
        const double *u = r->sphere[i + d][k];
        glVertex3d(c[0] + rad * u[0], c[1] + rad * u[1], c[2] + rad * u[2]);
      }
    }
    glEnd();
  }
}

const uint8_t *sim_renderer_draw(sim_renderer *r, const sim_scene *sc, int board, const double q[SIM_JOINT_COUNT],
                                 sim_frame_info *info) {
  if (!OSMesaMakeCurrent(r->ctx, r->rgba, GL_UNSIGNED_BYTE, r->width, r->height)) return NULL;
  OSMesaPixelStore(OSMESA_Y_UP, 0);
  glViewport(0, 0, r->width, r->height);
  glDisable(GL_DITHER);
  glDisable(GL_LIGHTING);
  glDisable(GL_CULL_FACE);
  glShadeModel(GL_FLAT);
  glClearColor(sc->background[0] / 255.0f, sc->background[1] / 255.0f, sc->background[2] / 255.0f, 1.0f);
  glClearStencil(0);
  glClear(GL_COLOR_BUFFER_BIT | GL_DEPTH_BUFFER_BIT | GL_STENCIL_BUFFER_BIT);

  sim_camera_model cm = sim_camera_nao(r->width, r->height);
  const double n = 0.01, f = 1000.0, tx = tan(cm.hfov / 2), ty = tan(cm.vfov / 2);
  glMatrixMode(GL_PROJECTION);
  glLoadIdentity();
  glFrustum(-n * tx, n * tx, -n * ty, n * ty, n, f);
  sim_pose cam;
  sim_nao_camera_pose(q[SIM_HEAD_YAW], q[SIM_HEAD_PITCH], &cam);
  GLdouble m[16];
  view_matrix(&cam, m);
  glMatrixMode(GL_MODELVIEW);
  glLoadMatrixd(m);

  /* The wall and its board lie behind everything: painter's order, no depth. */
  glDisable(GL_DEPTH_TEST);
  glDisable(GL_STENCIL_TEST);
  if (board >= 0 && board < sc->n_boards) draw_board(r, sc, board);

  glEnable(GL_DEPTH_TEST);
  glDepthFunc(GL_LESS);
  sim_pose fr[SIM_ARM_FRAMES];
  sim_nao_arm_frames(&q[SIM_ARM_FIRST], fr);
  GLdouble lm[16];
  glPushMatrix();
  pose_matrix(&fr[1], lm);
  glMultMatrixd(lm);
  glColor3ub(210, 210, 210);
  draw_box(-0.02, 0.105, 0.025, 0.025); /* upper arm: shoulder to elbow */
  glPopMatrix();
  glPushMatrix();
  pose_matrix(&fr[3], lm);
  glMultMatrixd(lm);
  glColor3ub(185, 185, 185);
  draw_box(-0.015, SIM_HAND_X - 0.03, 0.022, 0.022); /* forearm up to the hand */
  glPopMatrix();

  /* The ball last, marking its visible pixels in the stencil buffer. */
  if (sc->ball) {
    glEnable(GL_STENCIL_TEST);
    glStencilFunc(GL_ALWAYS, 1, 0xff);
    glStencilOp(GL_KEEP, GL_KEEP, GL_REPLACE);
    glColor3ub(sc->ball_rgb[0], sc->ball_rgb[1], sc->ball_rgb[2]);
    double c[3];
    sim_pose_apply(&fr[4], sc->ball_offset, c);
    draw_sphere(r, c, sc->ball_radius);
    glDisable(GL_STENCIL_TEST);
  }
  glFinish();
  for (size_t i = 0, np = (size_t)r->width * r->height; i < np; i++) memcpy(r->rgb + 3 * i, r->rgba + 4 * i, 3);
  if (info) {
    memset(info, 0, sizeof *info);
    if (sc->ball) {
      glPixelStorei(GL_PACK_ALIGNMENT, 1);
      glReadPixels(0, 0, r->width, r->height, GL_STENCIL_INDEX, GL_UNSIGNED_BYTE, r->stencil);
      double su = 0, sv = 0;
      for (int row = 0; row < r->height; row++) {
        const uint8_t *s = r->stencil + (size_t)row * r->width;
        for (int u = 0; u < r->width; u++) {
          if (!s[u]) continue;
          info->ball_pixels++;
          su += u + 0.5, sv += (r->height - 1 - row) + 0.5; /* GL rows are bottom-up */
        }
      }
      if (info->ball_pixels) info->ball_centroid[0] = su / info->ball_pixels, info->ball_centroid[1] = sv / info->ball_pixels;
    }
  }
  return r->rgb;
}
