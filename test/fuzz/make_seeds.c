/* Writes a seed corpus of real messages (without their fingerprint, which
 * the fuzz harness prepends) into DIR/<type>/. Usage: make_seeds DIR */
#include <stdio.h>
#include <string.h>
#include <sys/stat.h>

#include "idra_msgs.h"

static uint8_t buf[1 << 16];

static void save(const char *dir, const char *type, int n, int k) {
  char path[512];
  snprintf(path, sizeof path, "%s/%s", dir, type);
  mkdir(path, 0777);
  snprintf(path, sizeof path, "%s/%s/seed%d", dir, type, k);
  FILE *f = fopen(path, "wb");
  if (!f || n < 8 || fwrite(buf + 8, 1, (size_t)n - 8, f) != (size_t)n - 8) perror(path);
  if (f) fclose(f);
}

int main(int argc, char **argv) {
  if (argc != 2) return 2;
  const char *d = argv[1];
  mkdir(d, 0777);
  char *names[4] = {"RShoulderPitch", "RShoulderRoll", "RElbowYaw", "RElbowRoll"};
  float rows[4][8] = {{0}}, *prof[4] = {rows[0], rows[1], rows[2], rows[3]};
  double t[4] = {0.1, 0.2, 0.3, 0.4}, v[4] = {0, 1, 2, 3};
  for (int k = 1; k <= 2; k++) {
    idra_motor_command_t mc = {.seq = k, .num_joints = 2 * k, .name = names, .samples = 4 * k, .profile = prof, .duration = 1, .stroke = 1};
    save(d, "motor_command", idra_motor_command_t_encode(buf, 0, sizeof buf, &mc), k);
    idra_joint_command_t jc = {.seq = k, .num_joints = 2 * k, .name = names, .target = t, .max_speed = v};
    save(d, "joint_command", idra_joint_command_t_encode(buf, 0, sizeof buf, &jc), k);
    idra_joint_state_t js = {.seq = k, .num_joints = 2 * k, .name = names, .position = t, .velocity = v};
    save(d, "joint_state", idra_joint_state_t_encode(buf, 0, sizeof buf, &js), k);
    idra_scene_command_t sc = {.seq = k, .board = k == 1 ? "A" : "B"};
    save(d, "scene_command", idra_scene_command_t_encode(buf, 0, sizeof buf, &sc), k);
    static uint8_t px[8 * 6 * 3];
    idra_image_t im = {.seq = k, .width = 8, .height = 6 / k, .channels = 3, .pixel_format = IDRA_IMAGE_T_FORMAT_RGB8,
                       .row_stride = 24, .size = 24 * (6 / k), .data = px};
    save(d, "image", idra_image_t_encode(buf, 0, sizeof buf, &im), k);
    idra_sim_truth_t tr = {.seq = k, .board = "A", .ball_visible = k == 2};
    save(d, "sim_truth", idra_sim_truth_t_encode(buf, 0, sizeof buf, &tr), k);
    float act[3] = {0.1f, 0.2f, 0.3f};
    idra_im_status_t ims[2] = {{.name = "im1", .num_categories = 3, .activation = act}, {.name = "im2"}};
    idra_peer_status_t peers[2] = {{.name = "eye", .last_heard_s = 0.5f}, {.name = "arm", .last_heard_s = -1}};
    idra_status_t st = {.seq = k, .mode = 3, .num_modules = k, .modules = ims, .node = k == 1 ? "" : "body",
                        .waiting_for = "", .num_peers = k == 1 ? 0 : 2, .peers = peers};
    save(d, "status", idra_status_t_encode(buf, 0, sizeof buf, &st), k);
    int32_t vals[3] = {0, 65536, 32768};
    idra_module_link_t ml = {.seq = k, .session = 7, .node = "eye", .module = k == 1 ? "im1" : "",
                             .phase = IDRA_MODULE_LINK_T_PHASE_TRAINED, .scalar = IDRA_MODULE_LINK_T_SCALAR_FIXED,
                             .relevant = 32768, .ontogenetic = 16384, .num_values = k == 1 ? 3 : 0, .values = vals};
    save(d, "module_link", idra_module_link_t_encode(buf, 0, sizeof buf, &ml), k);
    idra_node_step_t ns = {.seq = k, .node = "body", .state = IDRA_NODE_STEP_T_STATE_READY, .nodes_heard = k,
                           .waiting_for = k == 1 ? "" : "eye"};
    save(d, "node_step", idra_node_step_t_encode(buf, 0, sizeof buf, &ns), k);
    idra_module_link_t two[2] = {ml, ml};
    two[1].module = "im2";
    idra_node_links_t nl = {.seq = k, .session = 7, .node = "eye", .prev_seq = k - 1, .stepped = k == 1,
                            .num_links = k, .links = two};
    save(d, "node_links", idra_node_links_t_encode(buf, 0, sizeof buf, &nl), k);
  }
  return 0;
}
