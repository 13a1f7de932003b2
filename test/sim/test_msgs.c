/* Checked decoding (lcmtypes/idra_msgs.h) and LCM URL validation
 * (lcmtypes/lcm_url.h): real messages pass and round-trip; every truncation,
 * negative or huge length, bad string, wrong fingerprint and trailing byte
 * is refused with its reason, without crashing or allocating. */
#define _POSIX_C_SOURCE 200809L
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <string.h>

#include <cmocka.h>

#include <lcm/eventlog.h>
#include <stdio.h>
#include <stdlib.h>
#include <unistd.h>

#include "idra_msgs.h"
#include "lcm_url.h"
#include "log_reader.h"

static uint8_t buf[1 << 16];

static int encode_motor(int joints, int samples) {
  static char *names[4] = {"RShoulderPitch", "RShoulderRoll", "RElbowYaw", "RElbowRoll"};
  static float rows[4][64];
  static float *prof[4];
  for (int i = 0; i < 4; i++) {
    prof[i] = rows[i];
    for (int k = 0; k < 64; k++) rows[i][k] = (float)(i - k) / 64.0f;
  }
  idra_motor_command_t m = {.utime = 1, .seq = 2, .session = 3, .num_joints = joints, .name = names,
                            .samples = samples, .profile = prof, .duration = 1.0, .stroke = 1.0};
  return idra_motor_command_t_encode(buf, 0, sizeof buf, &m);
}

/* Offset of the int32 after the 32-byte header: the first length field. */
#define FIRST_LEN 32

static void put_i32(uint8_t *p, int32_t v) {
  uint32_t u = (uint32_t)v;
  p[0] = (uint8_t)(u >> 24), p[1] = (uint8_t)(u >> 16), p[2] = (uint8_t)(u >> 8), p[3] = (uint8_t)u;
}

static void test_motor_command(void **state) {
  (void)state;
  int n = encode_motor(4, 50);
  assert_true(n > 0);
  idra_motor_command_t m;
  assert_int_equal(idra_msg_decode_motor_command(buf, (size_t)n, NULL, &m), IDRA_MSG_OK);
  assert_int_equal(m.num_joints, 4);
  assert_string_equal(m.name[3], "RElbowRoll");
  assert_true(m.profile[2][5] == (float)(2 - 5) / 64.0f);
  static uint8_t again[1 << 16];
  assert_int_equal(idra_motor_command_t_encode(again, 0, sizeof again, &m), n);
  assert_memory_equal(again, buf, (size_t)n);
  idra_motor_command_t_decode_cleanup(&m);
  /* Every truncation is refused. */
  for (int len = 0; len < n; len++) assert_int_equal(idra_msg_check_motor_command(buf, (size_t)len, NULL), IDRA_MSG_ETRUNCATED);
  assert_int_equal(idra_msg_check_motor_command(buf, (size_t)n + 1, NULL), IDRA_MSG_ETRAILING);
  assert_int_equal(idra_msg_check_motor_command(NULL, 10, NULL), IDRA_MSG_ETRUNCATED);
  /* Negative and huge joint counts. */
  put_i32(buf + FIRST_LEN, -1);
  assert_int_equal(idra_msg_decode_motor_command(buf, (size_t)n, NULL, &m), IDRA_MSG_ELENGTH);
  put_i32(buf + FIRST_LEN, 0x7fffffff);
  assert_int_equal(idra_msg_decode_motor_command(buf, (size_t)n, NULL, &m), IDRA_MSG_ELENGTH);
  /* Limits: 4 joints against a maximum of 3; 50 samples against 49. */
  n = encode_motor(4, 50);
  idra_msg_limits lim = idra_msg_default_limits();
  lim.max_joints = 3;
  assert_int_equal(idra_msg_check_motor_command(buf, (size_t)n, &lim), IDRA_MSG_ELENGTH);
  lim = idra_msg_default_limits();
  lim.max_samples = 49;
  assert_int_equal(idra_msg_check_motor_command(buf, (size_t)n, &lim), IDRA_MSG_ELENGTH);
  /* A string length of -5, one beyond the buffer, an interior NUL, no NUL. */
  put_i32(buf + FIRST_LEN + 4, -5);
  assert_int_equal(idra_msg_check_motor_command(buf, (size_t)n, NULL), IDRA_MSG_ELENGTH);
  put_i32(buf + FIRST_LEN + 4, n);
  assert_int_equal(idra_msg_check_motor_command(buf, (size_t)n, NULL), IDRA_MSG_ETRUNCATED);
  n = encode_motor(4, 50);
  buf[FIRST_LEN + 8 + 3] = 0; /* "RSh\0ulderPitch" */
  assert_int_equal(idra_msg_check_motor_command(buf, (size_t)n, NULL), IDRA_MSG_ESTRING);
  n = encode_motor(4, 50);
  buf[FIRST_LEN + 8 + 14] = 'x'; /* the terminating NUL overwritten */
  assert_int_equal(idra_msg_check_motor_command(buf, (size_t)n, NULL), IDRA_MSG_ESTRING);
  /* Another type's buffer. */
  n = encode_motor(4, 50);
  assert_int_equal(idra_msg_check_joint_command(buf, (size_t)n, NULL), IDRA_MSG_EFINGERPRINT);
  buf[0] ^= 1;
  assert_int_equal(idra_msg_check_motor_command(buf, (size_t)n, NULL), IDRA_MSG_EFINGERPRINT);
}

static void test_other_types(void **state) {
  (void)state;
  static uint8_t px[12 * 10 * 3];
  idra_image_t im = {.width = 12, .height = 10, .channels = 3, .pixel_format = IDRA_IMAGE_T_FORMAT_RGB8,
                     .row_stride = 36, .size = 360, .data = px};
  int n = idra_image_t_encode(buf, 0, sizeof buf, &im);
  assert_int_equal(idra_msg_check_image(buf, (size_t)n, NULL), IDRA_MSG_OK);
  im.size = 359, im.data = px;
  n = idra_image_t_encode(buf, 0, sizeof buf, &im);
  assert_int_equal(idra_msg_check_image(buf, (size_t)n, NULL), IDRA_MSG_EVALUE);
  im.size = 360, im.channels = 1;
  n = idra_image_t_encode(buf, 0, sizeof buf, &im);
  assert_int_equal(idra_msg_check_image(buf, (size_t)n, NULL), IDRA_MSG_EVALUE);

  char *names[2] = {"HeadYaw", "HeadPitch"};
  double t[2] = {0.1, 0.2}, v[2] = {0, 1};
  idra_joint_command_t jc = {.num_joints = 2, .name = names, .target = t, .max_speed = v};
  n = idra_joint_command_t_encode(buf, 0, sizeof buf, &jc);
  idra_joint_command_t jd;
  assert_int_equal(idra_msg_decode_joint_command(buf, (size_t)n, NULL, &jd), IDRA_MSG_OK);
  assert_true(jd.target[1] == 0.2);
  idra_joint_command_t_decode_cleanup(&jd);
  idra_joint_state_t js = {.num_joints = 2, .name = names, .position = t, .velocity = v};
  n = idra_joint_state_t_encode(buf, 0, sizeof buf, &js);
  assert_int_equal(idra_msg_check_joint_state(buf, (size_t)n, NULL), IDRA_MSG_OK);

  idra_scene_command_t sc = {.board = "B"};
  n = idra_scene_command_t_encode(buf, 0, sizeof buf, &sc);
  idra_scene_command_t sd;
  assert_int_equal(idra_msg_decode_scene_command(buf, (size_t)n, NULL, &sd), IDRA_MSG_OK);
  assert_string_equal(sd.board, "B");
  idra_scene_command_t_decode_cleanup(&sd);

  idra_sim_truth_t tr = {.board = "A"};
  n = idra_sim_truth_t_encode(buf, 0, sizeof buf, &tr);
  assert_int_equal(idra_msg_check_sim_truth(buf, (size_t)n, NULL), IDRA_MSG_OK);
  assert_int_equal(idra_msg_check_sim_truth(buf, (size_t)n - 1, NULL), IDRA_MSG_ETRUNCATED);

  float act[3] = {0.1f, 0.5f, 1.0f};
  idra_im_status_t ims[2] = {{.name = "im1", .num_categories = 3, .activation = act}, {.name = "im2"}};
  idra_peer_status_t peers[2] = {{.name = "eye", .last_heard_s = 0.25f}, {.name = "arm", .last_heard_s = -1, .ended = 1}};
  idra_status_t st = {.mode = IDRA_STATUS_T_MODE_RUN, .num_modules = 2, .modules = ims, .behavior_pick = -1,
                      .node = "body", .waiting_for = "[module im1] of node eye", .link_timeouts = 3,
                      .num_peers = 2, .peers = peers};
  n = idra_status_t_encode(buf, 0, sizeof buf, &st);
  idra_status_t sd2;
  assert_int_equal(idra_msg_decode_status(buf, (size_t)n, NULL, &sd2), IDRA_MSG_OK);
  assert_int_equal(sd2.modules[0].num_categories, 3);
  assert_string_equal(sd2.waiting_for, "[module im1] of node eye");
  assert_int_equal(sd2.num_peers, 2);
  assert_string_equal(sd2.peers[1].name, "arm");
  assert_true(sd2.peers[1].ended && sd2.peers[0].last_heard_s == 0.25f);
  idra_status_t_decode_cleanup(&sd2);
  assert_int_equal(idra_msg_check_status(buf, (size_t)n - 1, NULL), IDRA_MSG_ETRUNCATED);
  idra_msg_limits lim = idra_msg_default_limits();
  lim.max_categories = 2;
  assert_int_equal(idra_msg_check_status(buf, (size_t)n, &lim), IDRA_MSG_ELENGTH);
  lim = idra_msg_default_limits();
  lim.max_modules = 1; /* the peers' count has the modules' bound */
  st.num_modules = 1;
  n = idra_status_t_encode(buf, 0, sizeof buf, &st);
  assert_int_equal(idra_msg_check_status(buf, (size_t)n, &lim), IDRA_MSG_ELENGTH);

  idra_msg_counters c = {0};
  idra_msg_count(&c, IDRA_MSG_OK);
  idra_msg_count(&c, IDRA_MSG_ELENGTH);
  idra_msg_count(&c, IDRA_MSG_ELENGTH);
  assert_true(c.accepted == 1 && c.dropped == 2 && c.by_reason[-IDRA_MSG_ELENGTH] == 2);
  assert_string_equal(idra_msg_error_name(IDRA_MSG_ESTRING), "bad string");
}

/* The link messages of a placed net (issue 16): a real one round-trips; a
 * negative or huge length, a phase or scalar code out of range, truncation
 * and a trailing byte are refused with their reason. */
static void test_link_types(void **state) {
  (void)state;
  int32_t vals[3] = {0, 65536, -1};
  idra_module_link_t m = {.seq = 5, .node = "eye", .module = "im1", .phase = IDRA_MODULE_LINK_T_PHASE_READY,
                          .scalar = IDRA_MODULE_LINK_T_SCALAR_FIXED, .relevant = 32768, .ontogenetic = 16384,
                          .num_values = 3, .values = vals};
  int n = idra_module_link_t_encode(buf, 0, sizeof buf, &m);
  idra_module_link_t d;
  assert_int_equal(idra_msg_decode_module_link(buf, (size_t)n, NULL, &d), IDRA_MSG_OK);
  assert_true(d.seq == 5 && d.ontogenetic == 16384 && d.num_values == 3 && d.values[2] == -1 && !strcmp(d.module, "im1"));
  idra_module_link_t_decode_cleanup(&d);
  assert_int_equal(idra_msg_check_module_link(buf, (size_t)n - 1, NULL), IDRA_MSG_ETRUNCATED);
  assert_int_equal(idra_msg_check_module_link(buf, (size_t)n + 1, NULL), IDRA_MSG_ETRAILING);
  /* header 32, node "eye" (4 + 4), module "im1" (4 + 4): phase at 48, scalar 49, relevant 50, ontogenetic 54,
   * num_values 58 */
  const size_t at_phase = 48, at_num = 58;
  put_i32(buf + at_num, -3);
  assert_int_equal(idra_msg_check_module_link(buf, (size_t)n, NULL), IDRA_MSG_ELENGTH);
  put_i32(buf + at_num, 1 << 30);
  assert_int_equal(idra_msg_check_module_link(buf, (size_t)n, NULL), IDRA_MSG_ELENGTH);
  put_i32(buf + at_num, 3);
  buf[at_phase] = 7;
  assert_int_equal(idra_msg_check_module_link(buf, (size_t)n, NULL), IDRA_MSG_EVALUE);
  buf[at_phase] = 1, buf[at_phase + 1] = 2;
  assert_int_equal(idra_msg_check_module_link(buf, (size_t)n, NULL), IDRA_MSG_EVALUE);
  buf[at_phase + 1] = 0;
  assert_int_equal(idra_msg_check_module_link(buf, (size_t)n, NULL), IDRA_MSG_OK);
  buf[0] ^= 1;
  assert_int_equal(idra_msg_check_module_link(buf, (size_t)n, NULL), IDRA_MSG_EFINGERPRINT);

  idra_node_step_t st = {.seq = -1, .node = "body", .state = IDRA_NODE_STEP_T_STATE_READY, .nodes_heard = 1,
                         .waiting_for = ""};
  n = idra_node_step_t_encode(buf, 0, sizeof buf, &st);
  idra_node_step_t sd;
  assert_int_equal(idra_msg_decode_node_step(buf, (size_t)n, NULL, &sd), IDRA_MSG_OK);
  assert_string_equal(sd.node, "body");
  idra_node_step_t_decode_cleanup(&sd);
  /* the tail: state (1 byte), nodes_heard (4), waiting_for "" (4 + 1) */
  buf[n - 10] = 9; /* state */
  assert_int_equal(idra_msg_check_node_step(buf, (size_t)n, NULL), IDRA_MSG_EVALUE);
  buf[n - 10] = 1;
  put_i32(buf + n - 9, -1); /* nodes_heard */
  assert_int_equal(idra_msg_check_node_step(buf, (size_t)n, NULL), IDRA_MSG_EVALUE);
  assert_int_equal(idra_msg_check_node_step(buf, (size_t)n, NULL), IDRA_MSG_EVALUE);
  put_i32(buf + n - 9, 1);
  buf[n - 1] = 'x'; /* waiting_for not NUL-terminated */
  assert_int_equal(idra_msg_check_node_step(buf, (size_t)n, NULL), IDRA_MSG_ESTRING);
  buf[n - 1] = 0;
  assert_int_equal(idra_msg_check_node_step(buf, (size_t)n, NULL), IDRA_MSG_OK);
  put_i32(buf + 32, 1 << 20); /* the node's string length */
  assert_int_equal(idra_msg_check_node_step(buf, (size_t)n, NULL), IDRA_MSG_ETRUNCATED);
}

/* A node's links of a step in one message (link_messages = node): two
 * links round-trip; a bad stepped flag, more links than a node can send, a
 * bad link inside (its phase), truncation and a trailing byte are refused. */
static void test_node_links(void **state) {
  (void)state;
  int32_t vals[2] = {65536, 7};
  idra_module_link_t links[2] = {
      {.seq = 9, .node = "eye", .module = "", .phase = IDRA_MODULE_LINK_T_PHASE_TRAINED,
       .scalar = IDRA_MODULE_LINK_T_SCALAR_FIXED, .relevant = 100, .ontogenetic = 0, .num_values = 0, .values = NULL},
      {.seq = 9, .node = "eye", .module = "im1", .phase = IDRA_MODULE_LINK_T_PHASE_TRAINED,
       .scalar = IDRA_MODULE_LINK_T_SCALAR_FIXED, .relevant = 200, .ontogenetic = 50, .num_values = 2, .values = vals}};
  idra_node_links_t m = {.seq = 9, .session = 3, .node = "eye", .prev_seq = 8, .stepped = 1, .num_links = 2,
                         .links = links};
  int n = idra_node_links_t_encode(buf, 0, sizeof buf, &m);
  assert_true(n > 0);
  idra_node_links_t d;
  assert_int_equal(idra_msg_decode_node_links(buf, (size_t)n, NULL, &d), IDRA_MSG_OK);
  assert_true(d.prev_seq == 8 && d.stepped == 1 && d.num_links == 2 && d.links[1].values[1] == 7 &&
              !strcmp(d.links[1].module, "im1") && d.links[0].relevant == 100);
  idra_node_links_t_decode_cleanup(&d);
  assert_int_equal(idra_msg_check_node_links(buf, (size_t)n - 1, NULL), IDRA_MSG_ETRUNCATED);
  assert_int_equal(idra_msg_check_node_links(buf, (size_t)n + 1, NULL), IDRA_MSG_ETRAILING);
  /* header 32, node "eye" (4 + 4), prev_seq 8: stepped at 48, num_links 49, the first link's phase at
   * 53 + 24 (utime, seq, session) + node "eye" 8 + module "" 5 = 90 */
  const size_t at_stepped = 48, at_links = 49, at_phase = 90;
  buf[at_stepped] = 2;
  assert_int_equal(idra_msg_check_node_links(buf, (size_t)n, NULL), IDRA_MSG_EVALUE);
  buf[at_stepped] = 1;
  idra_msg_limits lim = idra_msg_default_limits();
  put_i32(buf + at_links, lim.max_links + 1);
  assert_int_equal(idra_msg_check_node_links(buf, (size_t)n, NULL), IDRA_MSG_ELENGTH);
  put_i32(buf + at_links, 2);
  buf[at_phase] = 5;
  assert_int_equal(idra_msg_check_node_links(buf, (size_t)n, NULL), IDRA_MSG_EVALUE);
  buf[at_phase] = IDRA_MODULE_LINK_T_PHASE_TRAINED;
  assert_int_equal(idra_msg_check_node_links(buf, (size_t)n, NULL), IDRA_MSG_OK);
  buf[7] ^= 1;
  assert_int_equal(idra_msg_check_node_links(buf, (size_t)n, NULL), IDRA_MSG_EFINGERPRINT);
}

/* log_reader reads what liblcm writes; bytes that are not an event are
 * skipped and counted, an event cut short ends the log. */
static void test_log_reader(void **state) {
  (void)state;
  char path[] = "/tmp/idra_log_reader_XXXXXX";
  int fd = mkstemp(path);
  assert_true(fd >= 0);
  close(fd);
  lcm_eventlog_t *w = lcm_eventlog_create(path, "w");
  assert_non_null(w);
  const char *chans[] = {"IDRA_CAMERA", "IDRA_JOINTS", "X"};
  for (int i = 0; i < 3; i++) {
    char data[40];
    memset(data, 'a' + i, sizeof data);
    lcm_eventlog_event_t ev = {.timestamp = 1000 + i, .channellen = (int32_t)strlen(chans[i]),
                               .channel = (char *)chans[i], .datalen = 10 * (i + 1), .data = data};
    assert_int_equal(lcm_eventlog_write_event(w, &ev), 0);
    if (i == 0) fwrite("junk", 1, 4, w->f); /* not an event */
  }
  lcm_eventlog_destroy(w);
  char why[256];
  log_reader *r = log_reader_open(path, why, sizeof why);
  assert_non_null(r);
  log_event ev;
  for (int i = 0; i < 3; i++) {
    assert_int_equal(log_reader_next(r, &ev), 1);
    assert_string_equal(ev.channel, chans[i]);
    assert_int_equal(ev.size, 10 * (i + 1));
    assert_true(ev.utime == 1000 + i && ((const char *)ev.data)[ev.size - 1] == 'a' + i);
  }
  assert_int_equal(log_reader_next(r, &ev), 0);
  const char *skip_why;
  assert_int_equal(log_reader_skipped(r, &skip_why), 4);
  assert_string_equal(skip_why, "no sync word");
  log_reader_close(r);
  /* the last event cut short: the log ends after the second */
  assert_int_equal(truncate(path, 28 + 11 + 10 + 4 + 28 + 11 + 20 + 28 + 1 + 10), 0);
  r = log_reader_open(path, why, sizeof why);
  assert_non_null(r);
  assert_true(log_reader_next(r, &ev) == 1 && log_reader_next(r, &ev) == 1 && !strcmp(ev.channel, "IDRA_JOINTS"));
  assert_int_equal(log_reader_next(r, &ev), 0);
  log_reader_close(r);
  unlink(path);
  assert_null(log_reader_open(path, why, sizeof why));
  assert_non_null(strstr(why, "cannot read"));
}

static void test_urls(void **state) {
  (void)state;
  char err[200];
  const char *good[] = {IDRA_LCM_DEFAULT_URL, "udpm://", "udpm://239.255.76.67", "udpm://239.255.76.67:7667",
                        "udpm://239.255.76.67:7667?ttl=0&recv_buf_size=2097152", "memq://",
                        "file:///tmp/x.log?mode=r&speed=0", "file://log.lcm"};
  for (size_t i = 0; i < sizeof good / sizeof *good; i++)
    if (idra_lcm_url_check(good[i], false, err, sizeof err)) fail_msg("%s refused: %s", good[i], err);
  const char *bad[] = {"", "239.255.76.67:7667", "tcpq://localhost", "udpm://239.255.76.67:7667?tll=0",
                       "udpm://239.255.76.67:7667?ttl=0&ttl=0", "udpm://239.255.76.67:7667?ttl=x",
                       "udpm://239.255.76.67:7667?ttl=256", "udpm://10.0.0.1:7667", "udpm://239.255.76.67:0",
                       "udpm://239.255.76.67:7667x", "udpm://239.255.76.67:7667?", "udpm://239.255.76.67?transmit_only=1",
                       "memq://x", "memq://?ttl=0", "file://", "file://x?mode=q", "file://x?speed=-1", "udpm://1.2.3"};
  for (size_t i = 0; i < sizeof bad / sizeof *bad; i++) {
    err[0] = 0;
    if (!idra_lcm_url_check(bad[i], true, err, sizeof err)) fail_msg("%s accepted", bad[i]);
    assert_true(err[0] != 0);
  }
  assert_int_equal(idra_lcm_url_check("udpm://239.255.76.67:7667?ttl=1", false, err, sizeof err), -1);
  assert_non_null(strstr(err, "--allow-network"));
  assert_int_equal(idra_lcm_url_check("udpm://239.255.76.67:7667?ttl=1", true, err, sizeof err), 0);
}

int main(void) {
  const struct CMUnitTest tests[] = {cmocka_unit_test(test_motor_command), cmocka_unit_test(test_other_types),
                                     cmocka_unit_test(test_link_types),
      cmocka_unit_test(test_node_links), cmocka_unit_test(test_log_reader),
                                     cmocka_unit_test(test_urls)};
  return cmocka_run_group_tests(tests, NULL, NULL);
}
