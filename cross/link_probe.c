/* Cortex-M4 link probe: references the public API so the linker pulls every
 * object of libidra into an image; scripts/cross-check.sh then verifies that
 * nothing in that image needs an allocator, stdio or the OS. */
#include "idra/agent.h"
#include "idra/arena.h"
#include "idra/behavior.h"
#include "idra/kmeans.h"
#include "idra/motor.h"
#include "idra/ontogenetic.h"
#include "idra/filters.h"
#include "idra/gaze.h"
#include "idra/crc32.h"
#include "idra/im.h"
#include "idra/net.h"
#include "idra/persist.h"
#include "idra/phylogenetic.h"
#include "idra/primitives.h"
#include "idra/profile.h"
#include "idra/ica.h"
#include "idra/rng.h"
#include "idra/scalar.h"
#include "idra/status.h"
#include "idra/vec.h"

static uint8_t arena_buf[16384];
static uint8_t ica_buf[16384];
static idra_s ica_data[8 * 2];
static uint8_t km_buf[2048];
volatile idra_s sink;

/* Motor System and agent: every public function referenced (a one-joint
 * agent on the joint vector; results only need to link). */
static uint8_t motor_buf[65536];
static idra_agent probe_agent;
static idra_motor probe_motor;
static uint8_t save_buf[4096];
static int idra_motor_probe(void) {
  idra_arena a;
  if (idra_arena_init(&a, motor_buf, sizeof motor_buf) != IDRA_OK) return 1;
  const idra_s lo[1] = {-IDRA_ONE}, hi[1] = {IDRA_ONE};
  idra_motor_behavior_params b = idra_motor_dynamic_params(1, lo, hi, 1, 2, 4);
  idra_motor_apply_preset(&b, idra_motor_preset_get(IDRA_PRESET_BEST));
  idra_motor_params mp = idra_motor_default_params(&b, 10, 1);
  mp.train_samples = 4;
  if (idra_motor_bytes(&mp) == 0 || idra_motor_init(&probe_motor, &mp, &a) != IDRA_OK) return 2;
  if (idra_motor_set_mode(&probe_motor, IDRA_MOTOR_COLLECT) != IDRA_OK) return 3;
  idra_s x[1] = {IDRA_HALF};
  idra_motor_input in = {{x}, IDRA_HALF, IDRA_HALF};
  idra_motor_output out;
  for (int k = 0; k < 4; k++)
    if (idra_motor_step(&probe_motor, &in, &out) != IDRA_OK) return 4;
  uint32_t c, q;
  idra_motor_progress(&probe_motor, &c, &q);
  if (!idra_motor_collect_done(&probe_motor) || idra_motor_fit(&probe_motor, &a) != IDRA_OK) return 5;
  size_t n = idra_motor_save_bytes(&probe_motor), len;
  if (n > sizeof save_buf || idra_motor_save(&probe_motor, save_buf, sizeof save_buf, &len) != IDRA_OK ||
      idra_motor_check(&probe_motor, save_buf, len) != IDRA_OK || idra_motor_load(&probe_motor, save_buf, len) != IDRA_OK)
    return 6;
  sink = (idra_s)idra_motor_fit_bytes(&mp) + (idra_s)c + (idra_s)q;

  static idra_net_module_desc mod;
  mod.layer = 1;
  mod.n_inputs = 1;
  mod.inputs[0] = (idra_net_input){IDRA_NET_FROM_FILTER, IDRA_FILTER_JOINT_VECTOR, 1, 0};
  mod.params = idra_im_default_params(1);
  mod.params.train_samples = 4;
  mod.params.kmeans.max_clusters = 2;
  static idra_agent_desc d;
  d.filters = 1u << IDRA_FILTER_JOINT_VECTOR;
  d.n_joints = 1;
  d.joint_lo[0] = -IDRA_ONE;
  d.joint_hi[0] = IDRA_ONE;
  d.phylogenetic.count = 0;
  d.net.n_modules = 1;
  d.net.modules = &mod;
  d.net.output = IDRA_NET_NONE;
  d.motor = mp;
  d.motor.behaviors[0].state_source = IDRA_STATE_JOINTS;
  size_t bytes, ws;
  if (idra_agent_bytes(&d, IDRA_IM_STORAGE_RUN, &bytes) != IDRA_OK || idra_agent_workspace_bytes(&d, &ws) != IDRA_OK)
    return 7;
  if (idra_arena_init(&a, motor_buf, sizeof motor_buf) != IDRA_OK ||
      idra_agent_init(&probe_agent, &d, IDRA_IM_STORAGE_RUN, &a, NULL, NULL) != IDRA_OK)
    return 8;
  idra_agent_input ain = {NULL, x};
  (void)idra_agent_step(&probe_agent, &ain, &out);
  idra_agent_progress pr;
  idra_agent_progress_get(&probe_agent, &pr);
  idra_s phy, rel;
  idra_agent_signals(&probe_agent, &phy, &rel);
  const idra_persist_origin origin = {.config_hash = 1, .tag = "probe"};
  idra_persist_info info = {0};
  if (idra_agent_save_bytes(&probe_agent) <= sizeof save_buf &&
      idra_agent_save(&probe_agent, &origin, save_buf, sizeof save_buf, &len) == IDRA_OK &&
      idra_persist_peek(save_buf, len, &info) == IDRA_OK)
    (void)idra_agent_load(&probe_agent, save_buf, len);
  sink = (idra_s)idra_persist_fault_name(info.fault)[0];
  sink = phy + rel + (idra_s)pr.collected;
  return 0;
}

/* Filters, instinct and gaze on a small frame (a 32 x 24 map fits the probe's arena). */
static uint8_t frame[32 * 24 * 3];
static _Alignas(16) uint8_t filter_buf[16 * 1024];
static int idra_filters_probe(void) {
  idra_arena a; /* in two parts, as a board's SRAM and CCM */
  if (idra_arena_init_split(&a, filter_buf, sizeof filter_buf / 2, filter_buf + sizeof filter_buf / 2,
                            sizeof filter_buf / 2) != IDRA_OK)
    return 1;
  idra_logpolar lp;
  idra_logpolar_params lpp = idra_logpolar_default_params(32, 24);
  lpp.rings = lpp.wedges = 8;
  idra_lpspectrum sp;
  idra_lpspectrum_params spp = idra_lpspectrum_default_params(32, 24);
  spp.geometry = lpp;
  spp.harmonics = 4;
  if (idra_logpolar_bytes(&lpp) == 0 || idra_lpspectrum_bytes(&spp) == 0) return 2;
  if (idra_logpolar_init(&lp, &lpp, &a) != IDRA_OK || idra_lpspectrum_init(&sp, &spp, &a) != IDRA_OK) return 3;
  idra_image img = idra_image_packed(frame, 32, 24, IDRA_PIXEL_RGB8);
  static idra_s gray[64], sat[64], spec[32], blur[64];
  if (idra_logpolar_gray(&lp, &img, gray) || idra_logpolar_saturation(&lp, &img, sat) ||
      idra_logpolar_gray_saturation(&lp, &img, gray, sat) || idra_logpolar_spectrum(&sp, &img, spec) ||
      idra_logpolar_blurred(&sp, &img, blur) || idra_cartesian_rgb(&img, filter_buf, sizeof filter_buf))
    return 4;
  idra_image camera = idra_image_packed(frame, 32, 24, IDRA_PIXEL_RGB565); /* a DMA buffer, read in place */
  if (idra_logpolar_gray_saturation(&lp, &camera, gray, sat) || idra_logpolar_spectrum(&sp, &camera, spec)) return 4;
  idra_jointvec jv;
  idra_s lo[2] = {-IDRA_ONE, 0}, hi[2] = {IDRA_ONE, IDRA_ONE}, q[2] = {0, IDRA_HALF}, jout[2];
  if (idra_jointvec_init(&jv, 2, lo, hi) || idra_joint_vector(&jv, q, jout)) return 5;
  idra_phylogenetic ph;
  idra_phylogenetic_params php = idra_phylogenetic_default_params();
  idra_filter_view views[IDRA_FILTER_KIND_COUNT] = {{0, 0}};
  views[IDRA_FILTER_LOGPOLAR_SATURATION].data = sat;
  views[IDRA_FILTER_LOGPOLAR_SATURATION].len = idra_logpolar_len(&lp);
  idra_s signal, yaw, pitch, v;
  idra_instinct_params ip = idra_instinct_saturation_fraction();
  if (idra_phylogenetic_init(&ph, &php) || idra_phylogenetic_step(&ph, views, &signal) ||
      idra_instinct_eval(&ip, sat, 64, &v))
    return 6;
  idra_gaze gz;
  idra_gaze_params gp = idra_gaze_default_params();
  if (idra_gaze_init(&gz, &gp, 1) || idra_gaze_step(&gz, signal, &yaw, &pitch)) return 7;
  idra_gaze_set(&gz, yaw, pitch);
  sink = spec[0] + blur[0] + jout[1] + v + idra_gaze_delta(&gp, signal) + idra_logpolar_ring_radius(&lpp, 3) +
         (idra_s)idra_lpspectrum_len(&sp);
  return 0;
}

/* Intentional Module, network and saved state on a tiny two-layer net. */
static _Alignas(16) uint8_t net_buf[24 * 1024];
static uint8_t blob_buf[4096];
static idra_net probe_net;
static int idra_net_probe(void) {
  idra_im_params p = idra_im_default_params(4);
  p.train_samples = 4;
  p.ica.max_components = 2;
  p.kmeans.max_clusters = 4;
  idra_net_module_desc m[2] = {{0}};
  m[0].name = "IM.1", m[0].layer = 1, m[0].n_inputs = 1, m[0].params = p;
  m[0].inputs[0] = (idra_net_input){IDRA_NET_FROM_FILTER, IDRA_FILTER_JOINT_VECTOR, 4, 0};
  m[1] = m[0];
  m[1].name = "IM.2", m[1].layer = 2;
  m[1].inputs[0] = (idra_net_input){IDRA_NET_FROM_MODULE, 0, 4, 0};
  idra_net_desc d = {2, m, {0}, IDRA_NET_NONE};
  d.filter_len[IDRA_FILTER_JOINT_VECTOR] = 4;
  size_t nb = 0, wb = 0;
  idra_net_error err;
  if (idra_net_validate(&d, &err) || idra_net_bytes(&d, IDRA_IM_STORAGE_TRAINING, &nb) ||
      idra_net_train_workspace_bytes(&d, &wb) || idra_net_find_module(&d, "IM.2") != 1)
    return 1;
  idra_arena a, ws;
  if (idra_arena_init(&a, net_buf, sizeof net_buf / 2) || idra_arena_init(&ws, net_buf + sizeof net_buf / 2, sizeof net_buf / 2) ||
      idra_net_init(&probe_net, &d, IDRA_IM_STORAGE_TRAINING, &a, &err))
    return 2;
  static idra_s x[4];
  idra_filter_view v[IDRA_FILTER_KIND_COUNT] = {{0}};
  v[IDRA_FILTER_JOINT_VECTOR] = (idra_filter_view){x, 4};
  uint32_t trained = 0;
  for (int t = 0; t < 12; t++) {
    for (int j = 0; j < 4; j++) x[j] = idra_from_int((t * (j + 1)) % 5);
    if (idra_net_step(&probe_net, v, IDRA_HALF) || idra_net_train(&probe_net, &ws, &trained)) return 3;
  }
  const idra_s *state;
  uint32_t len;
  idra_s rel;
  idra_net_output(&probe_net, &state, &len, &rel);
  idra_net_telemetry tm;
  idra_net_progress pr;
  idra_net_progress_get(&probe_net, &pr);
  if (idra_net_telemetry_get(&probe_net, 0, &tm)) return 4;
  size_t blen = 0;
  if (idra_net_save_blob(&probe_net, blob_buf, sizeof blob_buf, &blen) == IDRA_OK &&
      idra_net_load_blob(&probe_net, blob_buf, blen) != IDRA_OK)
    return 5;
  idra_persist_reader rd;
  idra_persist_chunk c;
  if (idra_persist_reader_init(&rd, blob_buf, blen) == IDRA_OK && idra_persist_find(&rd, IDRA_PERSIST_NET, 0, &c) == IDRA_OK) {
    sink = (idra_s)idra_persist_get_u32(&c);
    idra_persist_get_s(&c, x, 1);
    idra_acc acc;
    idra_persist_get_acc(&c, &acc, 1);
    sink = (idra_s)(idra_persist_get_u64(&c) + idra_persist_remaining(&c));
    if (idra_persist_chunk_at(&rd, 0, &c)) return 6;
  }
  idra_persist_writer w;
  if (idra_persist_writer_init(&w, blob_buf, sizeof blob_buf)) return 7;
  idra_persist_put_origin(&w, &(idra_persist_origin){0});
  idra_persist_chunk_begin(&w, 1, 0);
  idra_persist_put_bytes(&w, "x", 1);
  idra_persist_chunk_end(&w);
  if (idra_net_save(&probe_net, &w) || idra_persist_writer_finish(&w, &blen)) return 8;
  idra_im im;
  if (idra_im_init(&im, &p, IDRA_IM_STORAGE_RUN, &a) == IDRA_OK && idra_im_collect(&im, x) != IDRA_ESTATE) return 9;
  if (idra_im_step(&im, x, IDRA_HALF) || idra_im_params_check(&p) || idra_im_bytes(&p, IDRA_IM_STORAGE_RUN, &nb) ||
      idra_im_train_workspace_bytes(&p, &nb) || idra_im_activate(&im) != IDRA_ESTATE ||
      idra_im_train(&im, &ws, NULL) != IDRA_ESTATE)
    return 10;
  sink = state[0] + rel + tm.relevant + (idra_s)(len + pr.trained + idra_net_trained(&probe_net) + idra_im_categories(&im) +
         idra_im_output_len(&p) + idra_crc32(0, blob_buf, 4) + idra_net_save_bytes(&probe_net) + idra_net_blob_bytes(&probe_net));
  return 0;
}

int idra_link_probe(void);
int idra_link_probe(void) {
  idra_arena a;
  if (idra_arena_init(&a, arena_buf, sizeof arena_buf) != IDRA_OK) return 1;
  idra_s *v = idra_arena_zalloc(&a, 8 * sizeof(idra_s), 0);
  size_t total = 0;
  if (!v || idra_arena_size_add(&total, 8, 0) || idra_size_mul(&total, 2, 3)) return 2;
  idra_arena_reset(&a, idra_arena_mark(&a));
  idra_rng r;
  idra_rng_seed(&r, 1, 2);
  for (int i = 0; i < 8; i++) v[i] = idra_rng_gauss(&r);
  idra_s m[4];
  idra_mat_vec(m, v, v, 2, 4);
  idra_mat_tvec(m, v, v, 2, 4);
  idra_vec_axpy(v, IDRA_ONE, v, 8);
  idra_vec_scale(v, v, IDRA_HALF, 8);
  idra_vec_add(v, v, v, 8);
  idra_vec_sub(v, v, v, 8);
  idra_vec_fill(v, IDRA_ONE, 8);
  sink = idra_vec_dot(v, v, 8) + idra_vec_dist2(v, m, 4) + idra_vec_rms_dist(v, m, 4) +
         idra_vec_norm(v, 8) + idra_vec_sum(v, 8) + idra_vec_max(v, 8) +
         (idra_s)(idra_vec_argmax(v, 8) + idra_vec_argmin(v, 8)) + idra_rng_uniform(&r, 0, IDRA_ONE) +
         (idra_s)idra_rng_below(&r, 5);
  if (idra_vec_normalize(v, v, 8) != IDRA_OK) return 3;
  sink = idra_exp(v[0]) + idra_log(v[1]) + idra_tanh(v[2]) + idra_sin(v[3]) + idra_cos(v[4]) +
         idra_atan2(v[5], v[6]) + idra_sqrt(v[7]) + idra_div(v[0], v[1]) + idra_recip(v[2]);
  idra_primitives bank;
  idra_primitives_params pp = idra_primitives_default_params(20);
  if (idra_primitives_init(&bank, &pp, &a) != IDRA_OK) return 5;
  idra_s w[5], prof[20], traj[20];
  idra_profile_random_weights(&r, w, 5);
  idra_primitives_synthesize(&bank, w, prof);
  if (idra_profile_integrate(prof, 20, IDRA_ONE, 0, -IDRA_ONE, IDRA_ONE, traj) != IDRA_OK) return 6;
  sink = traj[19] + idra_primitives_centre(&pp, 0) + idra_primitive_value(&pp, 1, IDRA_ONE) +
         (idra_s)idra_primitives_bytes(&pp);
  idra_behavior beh;
  idra_behavior_params bp = idra_behavior_default_params(2, 5, 8, 8);
  idra_behavior_apply_preset(&bp, idra_motor_preset_get(IDRA_PRESET_BEST));
  if (idra_behavior_bytes(&bp) == 0 || idra_behavior_init(&beh, &bp, &a) != IDRA_OK) return 7;
  idra_behavior_choice choice;
  if (idra_behavior_step(&beh, 3, IDRA_HALF, &r, &choice) != IDRA_OK) return 8;
  idra_behavior_forget_previous(&beh);
  idra_s profiles[2 * 20];
  if (idra_behavior_profiles(&beh, &bank, choice.movement, profiles) != IDRA_OK) return 9;
  sink = profiles[0] + idra_behavior_cell(&beh, 3, 0, NULL) + idra_behavior_movement(&beh, 0)[0];

  /* FastICA: sizing, storage, training and projection. */
  idra_ica_params ip;
  idra_ica_params_default(&ip, 2, 8);
  ip.max_components = 2;
  idra_ica_model im;
  idra_arena ia;
  size_t mb = 0, wb = 0;
  if (idra_ica_model_bytes(&ip, &mb) || idra_ica_workspace_bytes(&ip, &wb) || mb + wb > sizeof ica_buf) return 10;
  if (idra_arena_init(&ia, ica_buf, sizeof ica_buf) || idra_ica_model_init(&im, &ip, &ia)) return 11;
  for (int i = 0; i < 16; i++) ica_data[i] = idra_rng_uniform(&r, -IDRA_ONE, IDRA_ONE);
  int rc = idra_ica_train(&im, &ip, ica_data, 8, &ia, NULL);
  if (rc != IDRA_OK && rc != IDRA_ENOCONV) return 12;
  idra_s proj[2];
  if (idra_ica_project(&im, ica_data, proj) || idra_ica_params_check(&ip)) return 13;
  sink = proj[0];
  /* k-means (online, queries, batch) and the Ontogenetic Module. */
  idra_arena ka;
  idra_kmeans km;
  idra_kmeans_params kp = idra_kmeans_default_params(4, 8);
  if (idra_arena_init(&ka, km_buf, sizeof km_buf) != IDRA_OK || idra_kmeans_init(&km, &kp, &ka) != IDRA_OK) return 20;
  uint32_t at;
  idra_kmeans_outcome what;
  if (idra_kmeans_update(&km, v, &at, &what) != IDRA_OK || idra_kmeans_nearest(&km, v, &at, m) != IDRA_OK) return 21;
  idra_s y[8];
  idra_kmeans_activations(&km, v, y);
  sink = y[0] + (idra_s)idra_kmeans_distances(&km, v, y) + idra_kmeans_activation(&kp, IDRA_ONE) +
         (idra_s)idra_kmeans_bytes(&kp);
  if (idra_kmeans_restore(&km, km.count, km.sums, km.counts) != IDRA_OK) return 22;
  idra_arena ws;
  if (idra_arena_init(&ws, km_buf + ka.used, sizeof km_buf - ka.used) != IDRA_OK) return 23;
  uint32_t chosen[2];
  idra_kmeans_batch_params kbp = {2, 10, NULL};
  if (idra_kmeans_plusplus(v, 2, 4, 2, &r, &ws, chosen) != IDRA_OK ||
      idra_kmeans_batch(&km, v, 2, &kbp, &r, &ws, chosen, NULL) < IDRA_ENOCONV)
    return 24;
  sink = (idra_s)idra_kmeans_batch_bytes(&kp, 2, 2);
  idra_kmeans_clear(&km);
  idra_ontogenetic o;
  idra_ontogenetic_params op = idra_ontogenetic_default_params(8);
  if (idra_ontogenetic_init(&o, &op, &ka) != IDRA_OK || idra_ontogenetic_grow(&o, 2) != IDRA_OK) return 25;
  idra_ontogenetic_learn(&o, y, IDRA_ONE);
  sink = idra_ontogenetic_signal(&o, y) + (idra_s)idra_ontogenetic_is_fixed(&o, 0) +
         (idra_s)idra_ontogenetic_bytes(&op);
  if (idra_ontogenetic_restore(&o, o.count, o.weights) != IDRA_OK) return 26;
  if (idra_filters_probe() != 0) return 30;
  if (idra_net_probe() != 0) return 31;
  if (idra_motor_probe() != 0) return 32;
  return idra_strerror(IDRA_EINVAL)[0] == 'i' ? 0 : 4;
}

/* Bare-metal entry: no C runtime, no startup files. */
void Reset_Handler(void);
void Reset_Handler(void) {
  (void)idra_link_probe();
  for (;;) {
  }
}
