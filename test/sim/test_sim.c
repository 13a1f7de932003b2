/* idra-sim engine (sim/sim.h): servos and limits, profile execution against
 * idra_profile_integrate(), camera frames against the pin-hole projection,
 * every shape kind, the ball against sim_truth, phases, contact, and
 * lockstep determinism of the encoded sensor messages. */
#include <math.h>
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include <cmocka.h>

#include "contact.h"
#include "idra/profile.h"
#include "idra_msgs.h"
#include "image_io.h"
#include "nao_kinematics.h"
#include "scene_images.h"
#include "sim.h"
#include "sim_lcm.h"

#ifndef SCENE_DIR
#error "SCENE_DIR must name config/scenes"
#endif

static sim_scene *load(const char *name) {
  static sim_scene scenes[4];
  static int next;
  sim_scene *sc = &scenes[next++ % 4];
  char path[512];
  snprintf(path, sizeof path, "%s/%s", SCENE_DIR, name);
  assert_int_equal(sim_scene_load(path, sc, stderr), 0);
  return sc;
}

static sim *make(const sim_scene *sc, bool render) {
  char err[128];
  sim *s = sim_create(sc, render, err, sizeof err);
  if (!s) fail_msg("sim_create: %s", err);
  return s;
}

static void move_to(sim *s, int n, const int *joints, const double *target) {
  double speed[SIM_JOINT_COUNT] = {0};
  assert_int_equal(sim_begin_targets(s, n, joints, target, speed), 0);
  sim_finish(s);
}

static void test_servo_and_limits(void **state) {
  (void)state;
  sim_scene *sc = load("exp1.ini");
  sim *s = make(sc, false);
  const int joints[6] = {0, 1, 2, 3, 4, 5};
  const double goals[3][6] = {{0.5, -0.3, 0.2, -0.5, 1.0, 1.0},
                              {-3.0, 2.0, -3.0, 1.0, 3.0, -1.0}, /* beyond every limit */
                              {1.9, 0.4, 1.0, 0.2, -1.5, 0.5}};
  for (int g = 0; g < 3; g++) {
    double speed[6] = {0};
    assert_int_equal(sim_begin_targets(s, 6, joints, goals[g], speed), 0);
    while (sim_moving(s)) {
      sim_tick(s);
      double q[6];
      sim_joints(s, q, NULL);
      for (int j = 0; j < 6; j++) {
        const sim_joint_info *ji = sim_nao_joint(j);
        if (q[j] < ji->lo - 1e-3 || q[j] > ji->hi + 1e-3) fail_msg("%s at %g beyond its limits", ji->name, q[j]);
      }
    }
    double q[6];
    sim_joints(s, q, NULL);
    for (int j = 0; j < 6; j++) {
      double want = sim_nao_clamp(j, goals[g][j]);
      if (fabs(q[j] - want) > 1e-3) fail_msg("goal %d: %s at %.6f, target %.6f", g, sim_nao_joint(j)->name, q[j], want);
    }
  }
  /* Refused commands: repeated joint, bad index, NaN. */
  const int dup[2] = {2, 2}, bad[1] = {9};
  const double t2[2] = {0, 0}, nan_t[1] = {NAN}, sp[2] = {0, 0};
  assert_int_equal(sim_begin_targets(s, 2, dup, t2, sp), -1);
  assert_int_equal(sim_begin_targets(s, 1, bad, t2, sp), -1);
  assert_int_equal(sim_begin_targets(s, 1, joints, nan_t, sp), -1);
  sim_destroy(s);
}

static void test_profile_matches_core(void **state) {
  (void)state;
  sim_scene *sc = load("exp1.ini"); /* no ball: nothing stops the arm */
  sim *s = make(sc, false);
  enum { S = 40 };
  const int joints[4] = {SIM_R_SHOULDER_PITCH, SIM_R_SHOULDER_ROLL, SIM_R_ELBOW_YAW, SIM_R_ELBOW_ROLL};
  float profile[4 * S];
  for (int i = 0; i < 4; i++)
    for (int k = 0; k < S; k++) profile[i * S + k] = (float)((i % 2 ? -1.0 : 1.0) * sin(M_PI * (k + 0.5) / S) * (0.6 + 0.3 * i));
  for (int round = 0; round < 2; round++) { /* the second starts where the first ended */
    double q0[6];
    sim_joints(s, q0, NULL);
    assert_int_equal(sim_begin_profile(s, 4, joints, S, profile, 1.0, 1.0), 0);
    sim_finish(s);
    double q[6];
    sim_joints(s, q, NULL);
    for (int i = 0; i < 4; i++) {
      const sim_joint_info *ji = sim_nao_joint(joints[i]);
      idra_s a[S], out[S];
      for (int k = 0; k < S; k++) a[k] = idra_from_double(profile[i * S + k]);
      assert_int_equal(idra_profile_integrate(a, S, idra_from_double(1.0), idra_from_double(q0[joints[i]]),
                                              idra_from_double(ji->lo), idra_from_double(ji->hi), out),
                       IDRA_OK);
      int n = 0;
      const double *traj = sim_last_trajectory(s, joints[i], &n);
      assert_non_null(traj);
      assert_int_equal(n, S);
      for (int k = 0; k < S; k++) assert_true(traj[k] == idra_to_double(out[k])); /* exactly the core's */
      double want = sim_nao_clamp(joints[i], idra_to_double(out[S - 1]));
      if (fabs(q[joints[i]] - want) > 1e-3) fail_msg("%s ended at %.6f, profile says %.6f", ji->name, q[joints[i]], want);
    }
    assert_null(sim_last_trajectory(s, SIM_HEAD_YAW, NULL));
  }
  /* Refused: bad duration, NaN activation. */
  assert_int_equal(sim_begin_profile(s, 4, joints, S, profile, 0.0, 1.0), -1);
  profile[3] = NAN;
  assert_int_equal(sim_begin_profile(s, 4, joints, S, profile, 1.0, 1.0), -1);
  sim_destroy(s);
}

/* The pixel (u, v) of an RGB frame. */
static const uint8_t *pixel(const uint8_t *rgb, int w, double u, double v) {
  return rgb + 3 * ((size_t)floor(v) * (size_t)w + (size_t)floor(u));
}

static bool near_colour(const uint8_t *p, const uint8_t *c, int tol) {
  return abs(p[0] - c[0]) <= tol && abs(p[1] - c[1]) <= tol && abs(p[2] - c[2]) <= tol;
}

/* Aims the camera's optical axis at wall point (wx, wy) (a few iterations
 * of the kinematics: the camera sits off the yaw/pitch axes). */
static void look_at(sim *s, const sim_scene *sc, double wx, double wy) {
  double yaw = 0, pitch = 0;
  for (int it = 0; it < 20; it++) {
    sim_pose cam;
    sim_nao_camera_pose(yaw, pitch, &cam);
    double p[3];
    sim_wall_to_torso(sc->wall_distance, wx, wy, p);
    double d[3] = {p[0] - cam.p[0], p[1] - cam.p[1], p[2] - cam.p[2]};
    double axis[3] = {cam.r[0][0], cam.r[1][0], cam.r[2][0]};
    yaw += atan2(d[1], d[0]) - atan2(axis[1], axis[0]);
    pitch += atan2(-d[2], hypot(d[0], d[1])) - atan2(-axis[2], hypot(axis[0], axis[1]));
  }
  const int joints[2] = {SIM_HEAD_YAW, SIM_HEAD_PITCH};
  const double t[2] = {yaw, pitch};
  move_to(s, 2, joints, t);
}

/* Every shape of the board in view at its projected centre, in its colour,
 * with the board colour just outside its radius. */
static void check_board(sim *s, const sim_scene *sc, int b) {
  const sim_board *bd = &sc->boards[b];
  sim_camera_model cm = sim_camera_nao(sc->camera_width, sc->camera_height);
  for (int i = 0; i < bd->n_shapes; i++) {
    const sim_shape *sh = &bd->shapes[i];
    double wx = bd->cx + sh->cx, wy = bd->cy + sh->cy;
    look_at(s, sc, wx, wy);
    sim_truth tr;
    const uint8_t *rgb = sim_frame(s, &tr);
    assert_non_null(rgb);
    double q[6], p[3], uv[2];
    sim_joints(s, q, NULL);
    sim_pose cam;
    sim_nao_camera_pose(q[0], q[1], &cam);
    sim_wall_to_torso(sc->wall_distance, wx, wy, p);
    assert_true(sim_camera_project(&cm, &cam, p, uv, NULL));
    if (fabs(uv[0] - 80) > 2 || fabs(uv[1] - 60) > 2) fail_msg("look_at missed: (%g, %g)", uv[0], uv[1]);
    assert_true(tr.gaze_valid && fabs(tr.gaze[0] - wx) < 0.02 && fabs(tr.gaze[1] - wy) < 0.02);
    const uint8_t *c = pixel(rgb, sc->camera_width, uv[0], uv[1]);
    if (!near_colour(c, sh->rgb, 2))
      fail_msg("board %s shape %d (%s): centre pixel (%d %d %d)", bd->name, i, sim_shape_kind_name(sh->kind), c[0], c[1], c[2]);
    /* A point 1.2 radii to the right of the centre is board-coloured. */
    double side[3];
    sim_wall_to_torso(sc->wall_distance, wx + 1.2 * sim_shape_radius(sh), wy, side);
    assert_true(sim_camera_project(&cm, &cam, side, uv, NULL));
    c = pixel(rgb, sc->camera_width, uv[0], uv[1]);
    if (!near_colour(c, bd->rgb, 2)) fail_msg("beside shape %d: (%d %d %d)", i, c[0], c[1], c[2]);
  }
}

static void test_camera_boards(void **state) {
  (void)state;
  sim_scene *sc = load("exp1.ini");
  sim *s = make(sc, true);
  sim_truth tr;
  const uint8_t *rgb = sim_frame(s, &tr);
  assert_non_null(rgb);
  /* Not all zero, and not one colour (NOTES.md: -lGL gives zero frames). */
  size_t nonzero = 0, black = 0, n = (size_t)sc->camera_width * sc->camera_height;
  for (size_t i = 0; i < n; i++) {
    nonzero += rgb[3 * i] || rgb[3 * i + 1] || rgb[3 * i + 2];
    black += !rgb[3 * i] && !rgb[3 * i + 1] && !rgb[3 * i + 2];
  }
  assert_true(nonzero > n / 2 && black > 20);
  check_board(s, sc, sim_scene_board(sc, "A"));
  sim_set_board(s, sim_scene_board(sc, "B"));
  check_board(s, sc, sim_scene_board(sc, "B"));
  /* Looking beyond the board's left edge shows the wall colour. */
  const sim_board *a = &sc->boards[0];
  sim_set_board(s, 0);
  look_at(s, sc, a->cx - a->width / 2 - 0.5, a->cy);
  rgb = sim_frame(s, &tr);
  assert_true(near_colour(pixel(rgb, sc->camera_width, 80, 60), sc->background, 0));
  sim_destroy(s);
}

static void test_every_shape_renders(void **state) {
  (void)state;
  char path[] = "/tmp/idra_sim_shapes_XXXXXX.ini";
  int fd = mkstemps(path, 4);
  assert_true(fd >= 0);
  FILE *f = fdopen(fd, "w");
  fprintf(f, "[scene]\nbackground = 90 90 90\nwall_distance = 1.0\nhead = 0 0\n");
  for (int k = 0; k < SIM_SHAPE_KIND_COUNT; k++) {
    fprintf(f, "[board b%d]\nsize = 1.0 0.8\ncentre = 0 0.17\ncolour = 255 255 255\n", k);
    fprintf(f, "[shape b%d]\nkind = %s\ncolour = 20 %d 200\ncentre = 0 0\nsize = 0.3\nrotation = 5\n", k,
            sim_shape_kind_name((sim_shape_kind)k), 10 * k);
  }
  fclose(f);
  sim_scene sc;
  assert_int_equal(sim_scene_load(path, &sc, stderr), 0);
  remove(path);
  sim *s = make(&sc, true);
  sim_camera_model cm = sim_camera_nao(sc.camera_width, sc.camera_height);
  sim_pose cam;
  sim_nao_camera_pose(0, 0, &cam);
  double fx = sim_camera_fx(&cm);
  for (int k = 0; k < SIM_SHAPE_KIND_COUNT; k++) {
    sim_set_board(s, k);
    const uint8_t *rgb = sim_frame(s, NULL);
    const sim_shape *sh = &sc.boards[k].shapes[0];
    size_t count = 0, n = (size_t)sc.camera_width * sc.camera_height;
    for (size_t i = 0; i < n; i++) count += near_colour(rgb + 3 * i, sh->rgb, 0);
    /* Area on the wall against pixels: fx^2 / depth^2 per m^2 (the board
     * faces the camera almost squarely). */
    double xy[2 * SIM_SHAPE_MAX_VERTICES], area = 0;
    size_t nv = sim_shape_polygon(sh, xy, SIM_SHAPE_MAX_VERTICES);
    for (size_t i = 0, j = nv - 1; i < nv; j = i++) area += (xy[2 * j] * xy[2 * i + 1] - xy[2 * i] * xy[2 * j + 1]) / 2;
    double depth = 1.0 - cam.p[0], want = area * fx * fx / (depth * depth);
    if (fabs(count - want) > 0.1 * want) fail_msg("%s: %zu pixels, expected about %.0f", sim_shape_kind_name(sh->kind), count, want);
    double p[3], uv[2];
    sim_wall_to_torso(1.0, 0, 0.17, p);
    assert_true(sim_camera_project(&cm, &cam, p, uv, NULL));
    assert_true(near_colour(pixel(rgb, sc.camera_width, uv[0], uv[1]), sh->rgb, 0));
  }
  sim_destroy(s);
  sim_scene_free(&sc);
}

/* An image board: a PNG with four coloured quadrants is stretched over the
 * board; looking at each quadrant's middle shows its colour, with the image's
 * row 0 at the top of the board. */
static void test_image_board(void **state) {
  (void)state;
  enum { IW = 64, IH = 48 };
  static uint8_t img[IW * IH * 3];
  const uint8_t quad[4][3] = {{250, 10, 10}, {10, 250, 10}, {10, 10, 250}, {250, 250, 10}}; /* TL TR BL BR */
  for (int y = 0; y < IH; y++)
    for (int x = 0; x < IW; x++) memcpy(img + 3 * (y * IW + x), quad[(y >= IH / 2) * 2 + (x >= IW / 2)], 3);
  char png[] = "/tmp/idra_sim_image_XXXXXX.png", ini[] = "/tmp/idra_sim_image_XXXXXX.ini";
  int pfd = mkstemps(png, 4), ifd = mkstemps(ini, 4);
  assert_true(pfd >= 0 && ifd >= 0);
  close(pfd);
  assert_int_equal(sim_image_write(png, img, IW, IH), 0);
  FILE *f = fdopen(ifd, "w");
  fprintf(f, "[scene]\nbackground = 90 90 90\nwall_distance = 1.0\nhead = 0 0\n");
  fprintf(f, "[board pic]\nsize = 1.2 0.9\ncentre = 0 0.17\ncolour = 255 255 255\nimage = %s\n", png);
  fclose(f);
  sim_scene sc;
  assert_int_equal(sim_scene_load(ini, &sc, stderr), 0);
  assert_string_equal(sc.boards[0].image_path, png);
  assert_null(sc.boards[0].image); /* the scene library records the file only */
  assert_int_equal(sim_scene_load_images(&sc, stderr), 0);
  remove(ini);
  remove(png);
  assert_non_null(sc.boards[0].image);
  assert_int_equal(sc.boards[0].image_width, IW);
  sim *s = make(&sc, true);
  const double qx[4] = {-0.3, 0.3, -0.3, 0.3}, qy[4] = {0.2225, 0.2225, -0.2225, -0.2225};
  for (int q = 0; q < 4; q++) {
    look_at(s, &sc, qx[q], 0.17 + qy[q]);
    const uint8_t *rgb = sim_frame(s, NULL);
    const uint8_t *c = pixel(rgb, sc.camera_width, 80, 60);
    if (!near_colour(c, quad[q], 12)) fail_msg("quadrant %d: (%d %d %d)", q, c[0], c[1], c[2]);
  }
  sim_destroy(s);
  sim_scene_free(&sc);
}

/* A right-arm pose that puts the whole ball in view, clear of the body. */
static bool find_ball_pose(const sim_scene *sc, double arm[4]) {
  sim_camera_model cm = sim_camera_nao(sc->camera_width, sc->camera_height);
  sim_pose cam;
  sim_nao_camera_pose(0, 0, &cam);
  double best = 1e9;
  bool found = false;
  for (double p = -1.5; p <= 1.0; p += 0.1)
    for (double r = -1.2; r <= 0.3; r += 0.1)
      for (double y = -2.0; y <= 2.0; y += 0.25)
        for (double e = 0.1; e <= 1.5; e += 0.1) {
          double q[4] = {p, r, y, e}, c[3], uv[2], depth;
          sim_nao_hand_point(q, sc->ball_offset, c);
          if (!sim_nao_ball_allowed(c, sc->ball_radius, 0, 0) || !sim_camera_project(&cm, &cam, c, uv, &depth)) continue;
          double rpx = sim_camera_fx(&cm) * sc->ball_radius / depth, off = hypot(uv[0] - 80, uv[1] - 60);
          if (uv[0] - rpx > 2 && uv[0] + rpx < 158 && uv[1] - rpx > 2 && uv[1] + rpx < 118 && off < best) {
            best = off, found = true;
            memcpy(arm, q, sizeof q);
          }
        }
  return found;
}

static void test_ball_truth(void **state) {
  (void)state;
  sim_scene *sc = load("exp2.ini");
  sim *s = make(sc, true);
  sim_truth tr;
  const uint8_t *rgb = sim_frame(s, &tr);
  assert_false(tr.ball_visible); /* arm hanging: no ball in view */
  assert_int_equal(tr.ball_pixels, 0);
  double arm[4];
  assert_true(find_ball_pose(sc, arm));
  const int joints[4] = {2, 3, 4, 5};
  move_to(s, 4, joints, arm);
  rgb = sim_frame(s, &tr);
  assert_true(tr.ball_visible && tr.ball_in_front && tr.ball_pixels > 50);
  const uint8_t red[3] = {255, 0, 0};
  assert_true(near_colour(pixel(rgb, sc->camera_width, tr.ball_image[0], tr.ball_image[1]), red, 0));
  size_t count = 0;
  double su = 0, sv = 0;
  for (int v = 0; v < sc->camera_height; v++)
    for (int u = 0; u < sc->camera_width; u++)
      if (near_colour(pixel(rgb, sc->camera_width, u, v), red, 0)) count++, su += u + 0.5, sv += v + 0.5;
  assert_int_equal(count, tr.ball_pixels);
  /* A sphere's image centroid sits slightly off the projected centre. */
  assert_true(fabs(su / count - tr.ball_image[0]) < 3 && fabs(sv / count - tr.ball_image[1]) < 3);
  double q[6], hand[3];
  sim_joints(s, q, NULL);
  sim_nao_hand_position(&q[2], hand);
  double ball[3];
  sim_nao_hand_point(&q[2], sc->ball_offset, ball);
  for (int i = 0; i < 3; i++) assert_true(fabs(tr.hand[i] - hand[i]) < 1e-12 && fabs(tr.ball[i] - ball[i]) < 1e-12);
  /* The head is fixed in this scene. */
  const int head[1] = {SIM_HEAD_YAW};
  const double t[1] = {0.3}, sp[1] = {0};
  assert_int_equal(sim_begin_targets(s, 1, head, t, sp), -1);
  sim_destroy(s);
}

static void test_contact_stops(void **state) {
  (void)state;
  sim_scene *sc = load("exp2.ini");
  sim *s = make(sc, false);
  /* Swing the hanging arm inwards through the torso, then up into the face. */
  const int joints[4] = {2, 3, 4, 5};
  const double into_torso[4] = {1.4, 0.3142, 0.0, 1.5};
  const double sp[4] = {0};
  assert_int_equal(sim_begin_targets(s, 4, joints, into_torso, sp), 0);
  while (sim_moving(s)) {
    sim_tick(s);
    double q[6], c[3];
    sim_joints(s, q, NULL);
    sim_nao_hand_point(&q[2], sc->ball_offset, c);
    assert_true(sim_contact_depth(c, sc->ball_radius, q[0], q[1]) < 1e-9);
  }
  sim_truth tr;
  sim_frame(s, &tr);
  assert_true(tr.contact);
  sim_destroy(s);
}

static void test_contact_agrees_with_geometry(void **state) {
  (void)state;
  uint32_t x = 12345;
  int disagree = 0, contacts = 0;
  for (int i = 0; i < 4000; i++) {
    double c[3];
    for (int k = 0; k < 3; k++) {
      x = x * 1664525u + 1013904223u;
      c[k] = (k == 2 ? 0.05 : 0.0) + 0.3 * ((x >> 8) / 16777216.0 - 0.5);
    }
    bool ccd = sim_contact_ball(c, 0.04, 0.2, -0.1), geo = !sim_nao_ball_allowed(c, 0.04, 0.2, -0.1);
    contacts += ccd;
    if (ccd != geo) {
      /* Only within a hair of the boundary. */
      double d = sim_contact_depth(c, 0.04, 0.2, -0.1);
      if (d > 1e-5) disagree++;
    }
  }
  assert_int_equal(disagree, 0);
  assert_true(contacts > 400 && contacts < 3600);
}

static void test_phases(void **state) {
  (void)state;
  sim_scene *sc = load("exp1.ini");
  sim *s = make(sc, false);
  int a = sim_scene_board(sc, "A"), b = sim_scene_board(sc, "B");
  assert_true(a >= 0 && b >= 0);
  sim_truth tr;
  for (long k = 0; k < 2500; k++) {
    int want = k < 1000 ? a : k < 2000 ? b : a;
    if (k == 1500) sim_set_board(s, a); /* a scene command holds until the next phase */
    if (k >= 1500 && k < 2000) want = a;
    sim_frame(s, &tr);
    if (tr.board != want) fail_msg("step %ld: board %d, expected %d", k, tr.board, want);
    assert_int_equal(tr.phase, k < 1000 ? 0 : k < 2000 ? 1 : 2);
    sim_advance(s);
  }
  sim_destroy(s);
}

/* Runs a scripted lockstep session and hashes every encoded sensor message. */
static uint64_t scripted_run(int steps, uint64_t seed) {
  sim_scene *sc = load("exp2.ini");
  sim *s = make(sc, true);
  uint64_t h = 1469598103934665603ull;
  static uint8_t buf[200000];
  idra_rng rng;
  idra_rng_seed(&rng, seed, 1);
  for (int k = 0; k < steps; k++) {
    sim_truth tr;
    const uint8_t *rgb = sim_frame(s, &tr);
    sim_msgs m;
    sim_msgs_fill(&m, s, sc, rgb, &tr, (int64_t)(sim_time(s) * 1e6 + 0.5), 42);
    int n1 = idra_image_t_encode(buf, 0, sizeof buf, &m.image);
    int n2 = idra_joint_state_t_encode(buf + n1, 0, (int)sizeof buf - n1, &m.joints);
    int n3 = idra_sim_truth_t_encode(buf + n1 + n2, 0, (int)sizeof buf - n1 - n2, &m.truth);
    assert_true(n1 > 0 && n2 > 0 && n3 > 0);
    for (int i = 0; i < n1 + n2 + n3; i++) h = (h ^ buf[i]) * 1099511628211ull;
    enum { S = 20 };
    const int joints[4] = {2, 3, 4, 5};
    float prof[4 * S];
    for (int i = 0; i < 4 * S; i++) prof[i] = idra_to_float(idra_rng_uniform(&rng, IDRA_C(-1.0), IDRA_ONE));
    assert_int_equal(sim_begin_profile(s, 4, joints, S, prof, 1.0, 1.0), 0);
    sim_finish(s);
    sim_advance(s);
  }
  sim_destroy(s);
  return h;
}

static void test_determinism(void **state) {
  (void)state;
  uint64_t a = scripted_run(25, 7), b = scripted_run(25, 7), c = scripted_run(25, 8);
  assert_true(a == b);
  assert_true(a != c);
}

int main(void) {
  const struct CMUnitTest tests[] = {
      cmocka_unit_test(test_servo_and_limits),  cmocka_unit_test(test_profile_matches_core),
      cmocka_unit_test(test_camera_boards),     cmocka_unit_test(test_every_shape_renders),
      cmocka_unit_test(test_image_board),
      cmocka_unit_test(test_ball_truth),        cmocka_unit_test(test_contact_stops),
      cmocka_unit_test(test_contact_agrees_with_geometry), cmocka_unit_test(test_phases),
      cmocka_unit_test(test_determinism),
  };
  return cmocka_run_group_tests(tests, NULL, NULL);
}
