#include "idra_msgs.h"

#include <string.h>

idra_msg_limits idra_msg_default_limits(void) {
  idra_msg_limits l = {32, 1024, 64, 4096, 4096, 16 << 20, 64, 4096, 16 * 68};
  return l;
}

const char *idra_msg_error_name(int error) {
  static const char *const names[IDRA_MSG_ERROR_KINDS] = {
      "ok", "truncated", "trailing bytes", "wrong fingerprint", "bad length", "bad string", "inconsistent fields",
      "decoder failed"};
  return error <= 0 && error > -IDRA_MSG_ERROR_KINDS ? names[-error] : "unknown";
}

void idra_msg_count(idra_msg_counters *c, int error) {
  if (!c) return;
  if (error == IDRA_MSG_OK) {
    c->accepted++;
    return;
  }
  c->dropped++;
  if (error < 0 && error > -IDRA_MSG_ERROR_KINDS) c->by_reason[-error]++;
}

/* A read cursor over the raw buffer; the first error sticks. */
typedef struct cursor {
  const uint8_t *p;
  size_t left;
  int err;
  const idra_msg_limits *lim;
} cursor;

static void fail(cursor *c, int err) {
  if (!c->err) c->err = err;
}

static int skip(cursor *c, size_t n) {
  if (c->err) return 0;
  if (n > c->left) {
    fail(c, IDRA_MSG_ETRUNCATED);
    return 0;
  }
  c->p += n, c->left -= n;
  return 1;
}

static uint64_t get_be(cursor *c, size_t n) {
  const uint8_t *p = c->p;
  if (!skip(c, n)) return 0;
  uint64_t v = 0;
  for (size_t i = 0; i < n; i++) v = (v << 8) | p[i];
  return v;
}

static int32_t get_i32(cursor *c) { return (int32_t)(uint32_t)get_be(c, 4); }

/* A length field that must lie in [lo, hi]. */
static int32_t get_len(cursor *c, int32_t lo, int32_t hi) {
  int32_t n = get_i32(c);
  if (c->err) return 0;
  if (n < lo || n > hi) {
    fail(c, IDRA_MSG_ELENGTH);
    return 0;
  }
  return n;
}

/* Skips n elements of size bytes each, refusing counts that overrun. */
static void skip_array(cursor *c, int64_t n, size_t size) {
  if (c->err) return;
  if (n < 0 || (uint64_t)n > c->left / size) {
    fail(c, IDRA_MSG_ETRUNCATED);
    return;
  }
  skip(c, (size_t)n * size);
}

/* LCM string: int32 length including the NUL, then the bytes. */
static void get_string(cursor *c) {
  int32_t n = get_i32(c);
  if (c->err) return;
  if (n < 1) {
    fail(c, IDRA_MSG_ELENGTH);
    return;
  }
  if ((size_t)n > c->left) {
    fail(c, IDRA_MSG_ETRUNCATED);
    return;
  }
  if (n - 1 > c->lim->max_string || c->p[n - 1] != 0 || memchr(c->p, 0, (size_t)n - 1)) {
    fail(c, IDRA_MSG_ESTRING);
    return;
  }
  skip(c, (size_t)n);
}

static void get_strings(cursor *c, int32_t n) {
  for (int32_t i = 0; i < n && !c->err; i++) get_string(c);
}

/* Fingerprint and the common utime, seq, session. */
static void begin(cursor *c, const void *buf, size_t len, const idra_msg_limits *lim, int64_t fingerprint,
                  idra_msg_limits *storage) {
  c->p = buf, c->left = buf ? len : 0, c->err = 0;
  if (!lim) *storage = idra_msg_default_limits(), lim = storage;
  c->lim = lim;
  if (c->left < 8) {
    fail(c, IDRA_MSG_ETRUNCATED);
    return;
  }
  if ((int64_t)get_be(c, 8) != fingerprint) fail(c, IDRA_MSG_EFINGERPRINT);
  skip(c, 3 * 8);
}

static int end(cursor *c) {
  if (!c->err && c->left) fail(c, IDRA_MSG_ETRAILING);
  return c->err;
}

int64_t idra_msg_fingerprint_image(void) { return __idra_image_t_get_hash(); }
int64_t idra_msg_fingerprint_joint_state(void) { return __idra_joint_state_t_get_hash(); }
int64_t idra_msg_fingerprint_motor_command(void) { return __idra_motor_command_t_get_hash(); }
int64_t idra_msg_fingerprint_joint_command(void) { return __idra_joint_command_t_get_hash(); }
int64_t idra_msg_fingerprint_scene_command(void) { return __idra_scene_command_t_get_hash(); }
int64_t idra_msg_fingerprint_sim_truth(void) { return __idra_sim_truth_t_get_hash(); }
int64_t idra_msg_fingerprint_status(void) { return __idra_status_t_get_hash(); }
int64_t idra_msg_fingerprint_module_link(void) { return __idra_module_link_t_get_hash(); }
int64_t idra_msg_fingerprint_node_step(void) { return __idra_node_step_t_get_hash(); }
int64_t idra_msg_fingerprint_node_links(void) { return __idra_node_links_t_get_hash(); }

int idra_msg_check_image(const void *buf, size_t len, const idra_msg_limits *limits) {
  cursor c;
  idra_msg_limits d;
  begin(&c, buf, len, limits, idra_msg_fingerprint_image(), &d);
  int32_t w = get_len(&c, 1, c.lim->max_width), h = get_len(&c, 1, c.lim->max_height);
  int32_t ch = get_i32(&c), fmt = get_i32(&c), stride = get_i32(&c);
  int32_t size = get_len(&c, 0, c.lim->max_image_bytes);
  if (!c.err) {
    int want_ch = fmt == IDRA_IMAGE_T_FORMAT_RGB8 ? 3 : fmt == IDRA_IMAGE_T_FORMAT_GRAY8 ? 1 : 0;
    if (!want_ch || ch != want_ch || stride < (int64_t)w * ch || (int64_t)size != (int64_t)stride * h)
      fail(&c, IDRA_MSG_EVALUE);
  }
  skip_array(&c, size, 1);
  return end(&c);
}

int idra_msg_check_joint_state(const void *buf, size_t len, const idra_msg_limits *limits) {
  cursor c;
  idra_msg_limits d;
  begin(&c, buf, len, limits, idra_msg_fingerprint_joint_state(), &d);
  int32_t n = get_len(&c, 0, c.lim->max_joints);
  get_strings(&c, n);
  skip_array(&c, 2 * (int64_t)n, 8);
  return end(&c);
}

int idra_msg_check_motor_command(const void *buf, size_t len, const idra_msg_limits *limits) {
  cursor c;
  idra_msg_limits d;
  begin(&c, buf, len, limits, idra_msg_fingerprint_motor_command(), &d);
  int32_t n = get_len(&c, 1, c.lim->max_joints);
  get_strings(&c, n);
  int32_t s = get_len(&c, 1, c.lim->max_samples);
  skip_array(&c, (int64_t)n * s, 4);
  skip_array(&c, 2, 8);
  return end(&c);
}

int idra_msg_check_joint_command(const void *buf, size_t len, const idra_msg_limits *limits) {
  cursor c;
  idra_msg_limits d;
  begin(&c, buf, len, limits, idra_msg_fingerprint_joint_command(), &d);
  int32_t n = get_len(&c, 1, c.lim->max_joints);
  get_strings(&c, n);
  skip_array(&c, 2 * (int64_t)n, 8);
  return end(&c);
}

int idra_msg_check_scene_command(const void *buf, size_t len, const idra_msg_limits *limits) {
  cursor c;
  idra_msg_limits d;
  begin(&c, buf, len, limits, idra_msg_fingerprint_scene_command(), &d);
  get_string(&c);
  return end(&c);
}

int idra_msg_check_sim_truth(const void *buf, size_t len, const idra_msg_limits *limits) {
  cursor c;
  idra_msg_limits d;
  begin(&c, buf, len, limits, idra_msg_fingerprint_sim_truth(), &d);
  get_string(&c);
  skip(&c, 4 + 1);                 /* phase, gaze_valid */
  skip(&c, 8 * (2 + 3 + 3 + 3 + 1)); /* gaze, camera, hand, ball, ball_radius */
  skip(&c, 1 + 4 + 1);             /* ball_visible, ball_pixels, ball_in_front */
  skip(&c, 8 * 2 + 1);             /* ball_image, contact */
  return end(&c);
}

int idra_msg_check_status(const void *buf, size_t len, const idra_msg_limits *limits) {
  cursor c;
  idra_msg_limits d;
  begin(&c, buf, len, limits, idra_msg_fingerprint_status(), &d);
  skip(&c, 1 + 4); /* mode, training_progress */
  int32_t n = get_len(&c, 0, c.lim->max_modules);
  for (int32_t i = 0; i < n && !c.err; i++) {
    get_string(&c);
    skip(&c, 3 * 4);
    int32_t k = get_len(&c, 0, c.lim->max_categories);
    skip_array(&c, k, 4);
    skip(&c, 4 + 4 + 1); /* winner, its weight, fixed */
  }
  skip(&c, 3 * 4 + 1 + 2 * 8); /* behavior states, movements, pick, pick kind, counters */
  get_string(&c);              /* node */
  get_string(&c);              /* waiting_for */
  skip(&c, 8);                 /* link_timeouts */
  int32_t peers = get_len(&c, 0, c.lim->max_modules);
  for (int32_t i = 0; i < peers && !c.err; i++) {
    get_string(&c);
    skip(&c, 4 + 1); /* last heard, ended */
  }
  return end(&c);
}

/* A module_link_t after its utime, seq and session. */
static void check_link_body(cursor *c) {
  get_string(c); /* node */
  get_string(c); /* module */
  int32_t phase = (int8_t)get_be(c, 1);
  int32_t scalar = (int8_t)get_be(c, 1);
  skip(c, 4 + 4); /* relevant, ontogenetic */
  int32_t n = get_len(c, 0, c->lim->max_categories);
  if (!c->err && (phase < IDRA_MODULE_LINK_T_PHASE_COLLECTING || phase > IDRA_MODULE_LINK_T_PHASE_TRAINED ||
                  (scalar != IDRA_MODULE_LINK_T_SCALAR_FIXED && scalar != IDRA_MODULE_LINK_T_SCALAR_FLOAT)))
    fail(c, IDRA_MSG_EVALUE);
  skip_array(c, n, 4);
}

int idra_msg_check_module_link(const void *buf, size_t len, const idra_msg_limits *limits) {
  cursor c;
  idra_msg_limits d;
  begin(&c, buf, len, limits, idra_msg_fingerprint_module_link(), &d);
  check_link_body(&c);
  return end(&c);
}

int idra_msg_check_node_links(const void *buf, size_t len, const idra_msg_limits *limits) {
  cursor c;
  idra_msg_limits d;
  begin(&c, buf, len, limits, idra_msg_fingerprint_node_links(), &d);
  get_string(&c); /* node */
  skip(&c, 8);    /* prev_seq */
  int32_t stepped = (int8_t)get_be(&c, 1);
  if (!c.err && stepped != 0 && stepped != 1) fail(&c, IDRA_MSG_EVALUE);
  int32_t n = get_len(&c, 0, c.lim->max_links);
  for (int32_t i = 0; i < n && !c.err; i++) {
    skip(&c, 3 * 8); /* a nested struct has no fingerprint: utime, seq, session */
    check_link_body(&c);
  }
  return end(&c);
}

int idra_msg_check_node_step(const void *buf, size_t len, const idra_msg_limits *limits) {
  cursor c;
  idra_msg_limits d;
  begin(&c, buf, len, limits, idra_msg_fingerprint_node_step(), &d);
  get_string(&c);
  int32_t state = (int8_t)get_be(&c, 1);
  int32_t heard = get_i32(&c);
  if (!c.err && (state < IDRA_NODE_STEP_T_STATE_READY || state > IDRA_NODE_STEP_T_STATE_WAITING || heard < 0))
    fail(&c, IDRA_MSG_EVALUE);
  get_string(&c);
  return end(&c);
}

/* Check, then run the generated decoder; it must consume every byte. */
#define DEFINE_DECODE(short_name, type)                                                                   \
  int idra_msg_decode_##short_name(const void *buf, size_t len, const idra_msg_limits *limits, type *out) { \
    int err = idra_msg_check_##short_name(buf, len, limits);                                             \
    if (err) return err;                                                                                 \
    if (len > (size_t)INT32_MAX) return IDRA_MSG_ELENGTH;                                                 \
    memset(out, 0, sizeof *out);                                                                         \
    int used = type##_decode(buf, 0, (int)len, out);                                                     \
    if (used != (int)len) {                                                                              \
      if (used >= 0) type##_decode_cleanup(out);                                                         \
      return IDRA_MSG_EDECODE;                                                                           \
    }                                                                                                    \
    return IDRA_MSG_OK;                                                                                  \
  }

DEFINE_DECODE(image, idra_image_t)
DEFINE_DECODE(joint_state, idra_joint_state_t)
DEFINE_DECODE(motor_command, idra_motor_command_t)
DEFINE_DECODE(joint_command, idra_joint_command_t)
DEFINE_DECODE(scene_command, idra_scene_command_t)
DEFINE_DECODE(sim_truth, idra_sim_truth_t)
DEFINE_DECODE(status, idra_status_t)
DEFINE_DECODE(module_link, idra_module_link_t)
DEFINE_DECODE(node_step, idra_node_step_t)
DEFINE_DECODE(node_links, idra_node_links_t)
