/* The daemon's state and per-message logic (core_app.h), moved out of
 * idra-core's main.c so that idra-run can drive it too. */
#define _POSIX_C_SOURCE 200809L
#include "core_app.h"
#include "placement.h"

#include <errno.h>
#include <signal.h>
#include <stdbool.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>

#include "atomic_file.h"
#include "lcm_url.h"

static void *xmalloc(size_t n) {
  void *p = malloc(n ? n : 1);
  if (!p) {
    fprintf(stderr, "idra-core: out of memory (%zu bytes)\n", n);
    exit(1);
  }
  return p;
}

static double elapsed_ms(const struct timespec *t0) {
  struct timespec t;
  clock_gettime(CLOCK_MONOTONIC, &t);
  return (double)(t.tv_sec - t0->tv_sec) * 1e3 + (double)(t.tv_nsec - t0->tv_nsec) / 1e6;
}

void core_pending_clear(core_pending *p) {
  if (p->have_image) idra_image_t_decode_cleanup(&p->image);
  memset(p, 0, sizeof *p);
}

/* "the net trains (3 of 5 modules trained, 933 steps)" and the like. */
static void rank_text(const idra_agent_rank *r, char *buf, size_t n) {
  snprintf(buf, n, "%s, %u module(s) trained, %llu steps learned",
           r->mode == IDRA_AGENT_TRAIN_NET ? "net training" : r->mode == IDRA_AGENT_TRAIN_MOTOR ? "motor training" : "trained",
           r->modules_trained, (unsigned long long)r->steps);
}

int core_app_save(core_app *a, const char *when) {
  if (!a->opt.state || a->opt.mode == ENGINE_RANDOM) return 0;
  idra_agent_rank now;
  idra_agent_rank_get(&a->eng.ag, &now);
  if (a->on_disk_known && !a->opt.overwrite_state && idra_agent_rank_cmp(&now, &a->on_disk) < 0) {
    /* the file being replaced becomes .prev, and the next save would drop it */
    char have[128], would[128];
    rank_text(&a->on_disk, have, sizeof have), rank_text(&now, would, sizeof would);
    fprintf(stderr, "idra-core: not saving (%s): %s is more trained (%s) than this state (%s); --overwrite-state replaces it\n",
            when, a->state_path, have, would);
    return -1;
  }
  void *data;
  size_t size;
  if (engine_save(&a->eng, &data, &size)) {
    fprintf(stderr, "idra-core: cannot serialise the state\n");
    return -1;
  }
  char why[256];
  int rc = atomic_file_write(a->state_path, data, size, why);
  free(data);
  if (rc) {
    fprintf(stderr, "idra-core: cannot save %s: %s\n", a->state_path, why);
    return -1;
  }
  a->on_disk = now, a->on_disk_known = 1;
  if (!a->opt.quiet) fprintf(stderr, "idra-core: state saved to %s (%zu bytes, %s)\n", a->state_path, size, when);
  return 0;
}

static void publish(core_app *a, const char *chan, const void *buf, int len, int64_t utime) {
  if (a->outlog) {
    lcm_eventlog_event_t ev = {0};
    ev.timestamp = utime;
    ev.channellen = (int32_t)strlen(chan);
    ev.channel = (char *)chan;
    ev.datalen = len;
    ev.data = (void *)buf;
    lcm_eventlog_write_event(a->outlog, &ev);
  } else {
    process_log_publish(a->lcm, a->record, chan, buf, (size_t)len);
  }
}

static void show_progress(core_app *a) {
  if (a->opt.quiet) return;
  double p = engine_progress(&a->eng);
  int pct = (int)(p * 100);
  if (isatty(2)) {
    char bar[41];
    int n = (int)(p * 40);
    for (int i = 0; i < 40; i++) bar[i] = i < n ? '#' : '.';
    bar[40] = '\0';
    fprintf(stderr, "\r%s [%s] %3d%%", a->mode == ENGINE_TRAIN_MOTOR ? "motor training" : "training", bar, pct);
    if (pct >= 100) fputc('\n', stderr);
  } else if (pct / 10 != a->last_pct / 10) {
    fprintf(stderr, "idra-core: %s %d%%\n", a->mode == ENGINE_TRAIN_MOTOR ? "motor training" : "training", pct);
  }
  a->last_pct = pct;
}

static void publish_status(core_app *a, const engine_output *out, int64_t utime, int64_t seq, int64_t session) {
  const engine *e = &a->eng;
  const idra_net *net = &e->ag.net;
  idra_status_t st;
  memset(&st, 0, sizeof st);
  st.utime = utime, st.seq = seq, st.session = session;
  st.mode = (int8_t)(a->mode == ENGINE_TRAIN_NET ? IDRA_STATUS_T_MODE_TRAIN_NET
                                                 : a->mode == ENGINE_TRAIN_MOTOR ? IDRA_STATUS_T_MODE_TRAIN_MOTOR
                                                                                 : IDRA_STATUS_T_MODE_RUN);
  st.training_progress = (float)engine_progress(e);
  st.num_modules = (int32_t)net->n_modules;
  idra_im_status_t mods[IDRA_NET_MAX_MODULES];
  float *acts[IDRA_NET_MAX_MODULES] = {0};
  for (uint32_t i = 0; i < net->n_modules; i++) {
    idra_net_telemetry t;
    memset(&mods[i], 0, sizeof mods[i]);
    if (idra_net_telemetry_get(net, i, &t) != IDRA_OK) continue;
    mods[i].name = (char *)a->cfg.net.modules[i].name;
    mods[i].phylogenetic = (float)idra_to_double(t.phylogenetic);
    mods[i].ontogenetic = (float)idra_to_double(t.ontogenetic);
    mods[i].relevant = (float)idra_to_double(t.relevant);
    mods[i].num_categories = (int32_t)t.categories;
    acts[i] = xmalloc(sizeof(float) * (t.categories + 1));
    mods[i].winner = -1;
    for (uint32_t k = 0; k < t.categories; k++) {
      acts[i][k] = (float)idra_to_double(t.activations[k]);
      if (mods[i].winner < 0 || t.activations[k] > t.activations[mods[i].winner]) mods[i].winner = (int32_t)k;
    }
    mods[i].activation = acts[i];
    if (mods[i].winner >= 0) { /* what the viewer shows of the winning category */
      const idra_ontogenetic *o = &net->modules[i].ontogenetic;
      mods[i].winner_weight = (float)idra_to_double(o->weights[mods[i].winner]);
      mods[i].winner_fixed = idra_ontogenetic_is_fixed(o, (uint32_t)mods[i].winner) != 0;
    }
  }
  st.modules = mods;
  st.behavior_pick = -1;
  if (out && out->n_motor > 0) { /* the first dynamic behavior's table (of those stepped here) */
    const idra_motor_command *c = out->motor[0];
    const idra_behavior *tb = &e->ag.motor.slots[out->motor_behavior[0]].table; /* motor and net indices agree */
    st.behavior_states = (int32_t)tb->n_states_seen, st.behavior_movements = (int32_t)tb->n_movements;
    st.behavior_pick = c->movement;
    st.behavior_pick_kind = (int8_t)(c->movement >= 0 ? c->pick : 0);
  }
  const core_node *nd = &a->node; /* link messages count as sensor messages do */
  st.dropped_messages = (int64_t)a->counters.dropped + nd->links_malformed + nd->links_foreign + nd->links_ahead;
  st.stale_messages = a->stale + a->incomplete + nd->links_stale;
  char waiting[160];
  idra_peer_status_t peers[CFG_MAX_NODES];
  st.node = (char *)(a->opt.node ? a->opt.node : "");
  st.waiting_for = waiting;
  st.peers = peers;
  st.num_peers = core_node_peers(a, peers, waiting, sizeof waiting, &st.link_timeouts);
  int len = idra_status_t_encoded_size(&st);
  uint8_t *buf = xmalloc((size_t)len);
  idra_status_t_encode(buf, 0, len, &st);
  publish(a, a->chan_status, buf, len, utime);
  free(buf);
  for (uint32_t i = 0; i < net->n_modules; i++) free(acts[i]);
}

/* The camera frame of a sensor set as the core reads it (NULL when the step has none). */
idra_image *core_pending_image(core_pending *p) {
  if (!p->have_image) return NULL;
  p->img.data = p->image.data;
  p->img.width = (uint16_t)p->image.width;
  p->img.height = (uint16_t)p->image.height;
  p->img.stride = (size_t)p->image.row_stride;
  p->img.format = p->image.pixel_format == IDRA_IMAGE_T_FORMAT_GRAY8 ? IDRA_PIXEL_GRAY8 : IDRA_PIXEL_RGB8;
  return &p->img;
}

/* Runs one agent step on the assembled sensor set and answers it (a node
 * of a placed net steps its part, core_node.c, and answers when done). */
static void run_step(core_app *a) {
  core_pending *p = &a->cur;
  if (a->answered && p->session == a->last_session && p->seq == a->last_seq) {
    /* The robot repeated a step (it did not get our command): the same answer, no second learning step. */
    if (a->cached_cmd) publish(a, a->cached_chan, a->cached_cmd, a->cached_len, p->utime);
    if (a->node.index >= 0) core_node_repeat(a);
    core_pending_clear(p);
    return;
  }
  if (a->answered && p->session != a->last_session && !a->opt.quiet)
    fprintf(stderr, "idra-core: new robot session %lld at seq %lld (no learning across the gap)\n",
            (long long)p->session, (long long)p->seq);
  if (a->node.index >= 0) {
    core_node_begin(a, p);
    return;
  }
  if (a->keep_times) clock_gettime(CLOCK_MONOTONIC, &a->step_began);
  engine_output out;
  char why[256];
  if (engine_step(&a->eng, core_pending_image(p), a->need_joints ? p->joints : NULL, &out, why, sizeof why)) {
    fprintf(stderr, "idra-core: step %lld dropped: %s\n", (long long)p->seq, why);
    a->counters.dropped++;
    core_pending_clear(p);
    return;
  }
  core_app_answer(a, p, &out, why);
}

static int64_t ns_of(const struct timespec *t) { return (int64_t)t->tv_sec * 1000000000 + t->tv_nsec; }

static void keep_step_time(core_app *a, int64_t seq) {
  if (a->n_times == a->cap_times) {
    size_t cap = a->cap_times ? 2 * a->cap_times : 4096;
    step_time *t = realloc(a->times, cap * sizeof *t);
    if (!t) return; /* the times are a measurement: the run goes on without them */
    a->times = t, a->cap_times = cap;
  }
  a->times[a->n_times++] = (step_time){seq, ns_of(&a->step_began), ns_of(&a->last_answer)};
}

int core_app_write_step_times(const core_app *a, const char *path) {
  FILE *f = fopen(path, "w");
  if (!f) return -1;
  for (size_t i = 0; i < a->n_times; i++)
    fprintf(f, "%lld %lld %lld\n", (long long)a->times[i].seq, (long long)a->times[i].began_ns,
            (long long)a->times[i].answered_ns);
  return fclose(f) ? -1 : 0;
}

void core_app_answer(core_app *a, core_pending *p, const engine_output *outp, const char *why) {
  const engine_output out = *outp;
  if (out.train_status) { /* this step's commands still go out; then idra-core stops, saving nothing new */
    fprintf(stderr, "idra-core: step %lld: %s\n", (long long)p->seq, why);
    a->fatal = 1;
    a->stop = 1;
    a->training_failed = 1;
  }
  free(a->cached_cmd);
  a->cached_cmd = NULL;
  const cfg_robot *r = &a->cfg.robot;
  const int commands = a->node.index < 0 || a->node.commands; /* one node sends what one process would */
  if (commands && out.n_motor > 0) {
    /* One movement per step: the first dynamic behavior's (the simulator executes one command per step). */
    const idra_motor_command *c = out.motor[0];
    const cfg_robot_behavior *rb = &r->behaviors[a->cfg.net.behaviors[out.motor_behavior[0]].robot_behavior];
    idra_motor_command_t mc;
    memset(&mc, 0, sizeof mc);
    char *names[IDRA_BEHAVIOR_MAX_ACTUATORS];
    float prof[IDRA_BEHAVIOR_MAX_ACTUATORS * 1024];
    float *rows[IDRA_BEHAVIOR_MAX_ACTUATORS];
    for (uint32_t j = 0; j < c->n_actuators; j++) {
      names[j] = (char *)r->actuators[rb->actuators[j]].name;
      rows[j] = prof + (size_t)j * c->samples;
      for (uint32_t k = 0; k < c->samples; k++) rows[j][k] = (float)idra_to_double(c->profiles[j * c->samples + k]);
    }
    mc.utime = p->utime, mc.seq = p->seq, mc.session = p->session;
    mc.num_joints = (int32_t)c->n_actuators, mc.name = names, mc.samples = (int32_t)c->samples, mc.profile = rows;
    mc.duration = idra_to_double(c->duration), mc.stroke = idra_to_double(c->stroke);
    a->cached_len = idra_motor_command_t_encoded_size(&mc);
    a->cached_cmd = xmalloc((size_t)a->cached_len);
    idra_motor_command_t_encode(a->cached_cmd, 0, a->cached_len, &mc);
    a->cached_chan = a->chan_motor_cmd;
    publish(a, a->cached_chan, a->cached_cmd, a->cached_len, p->utime);
  } else if (commands && out.has_gaze) {
    const cfg_robot_behavior *rb = &r->behaviors[a->cfg.net.behaviors[out.gaze_behavior].robot_behavior];
    idra_joint_command_t jc;
    memset(&jc, 0, sizeof jc);
    char *names[2];
    double target[2] = {out.yaw, out.pitch}, speed[2] = {rb->max_speed, rb->max_speed};
    for (int i = 0; i < 2; i++) names[i] = (char *)r->actuators[rb->actuators[i]].name;
    jc.utime = p->utime, jc.seq = p->seq, jc.session = p->session;
    jc.num_joints = 2, jc.name = names, jc.target = target, jc.max_speed = speed;
    a->cached_len = idra_joint_command_t_encoded_size(&jc);
    a->cached_cmd = xmalloc((size_t)a->cached_len);
    idra_joint_command_t_encode(a->cached_cmd, 0, a->cached_len, &jc);
    a->cached_chan = a->chan_joint_cmd;
    publish(a, a->cached_chan, a->cached_cmd, a->cached_len, p->utime);
  }
  a->answered = 1, a->last_session = p->session, a->last_seq = p->seq;
  clock_gettime(CLOCK_MONOTONIC, &a->last_answer);
  if (a->steps_done++ == 0) a->first_answer = a->last_answer;
  if (a->keep_times) keep_step_time(a, p->seq);
  if (a->mode != ENGINE_RUN) {
    show_progress(a);
    int now = engine_mode_get(&a->eng);
    if (now != a->mode) { /* the agent trained the net (or built the motor clusters) after this step */
      int was = a->mode;
      a->last_pct = -10;
      a->mode = now;
      core_app_save(a, was == ENGINE_TRAIN_NET ? "after training" : "after motor training");
      if (!a->opt.quiet && now == ENGINE_TRAIN_MOTOR) fprintf(stderr, "idra-core: motor training (collecting states)\n");
      if ((int)a->opt.mode == was) a->stop = 1;
    }
  }
  publish_status(a, &out, p->utime, p->seq, p->session);
  if (a->cfg.net.save_every && a->steps_done % a->cfg.net.save_every == 0) core_app_save(a, "periodic");
  if (a->opt.steps > 0 && a->steps_done >= a->opt.steps) a->stop = 1;
  core_pending_clear(p);
}

/* A sensor message of the running session is taken if its seq is the last
 * answered step's (a repeat) or at most seq_window past it: one forged far
 * seq must not make every real message stale. Older ones are stale; newer
 * ones beyond the window are dropped, and after seq_resync of them in a row
 * the next is taken (the robot's counter really jumped). */
static int seq_accepted(core_app *a, int64_t seq, int64_t session) {
  if (!a->answered || session != a->last_session) return 1;
  if (seq < a->last_seq) {
    a->stale++;
    return 0;
  }
  if (seq - a->last_seq <= a->cfg.robot.seq_window || a->drops_in_a_row >= a->cfg.robot.seq_resync) {
    a->drops_in_a_row = 0;
    return 1;
  }
  a->out_of_window++;
  a->drops_in_a_row++;
  return 0;
}

/* A message of step (seq, session): starts a new set or completes the current one. */
static void sensor_arrived(core_app *a, int64_t seq, int64_t session, int64_t utime) {
  core_pending *p = &a->cur;
  if (p->active && (p->seq != seq || p->session != session)) {
    a->incomplete++;
    core_pending_clear(p);
  }
  if (!p->active) {
    p->active = 1, p->seq = seq, p->session = session, p->utime = utime;
    clock_gettime(CLOCK_MONOTONIC, &p->started);
  }
}

static void maybe_complete(core_app *a) {
  core_pending *p = &a->cur;
  if (a->node.index >= 0 && core_node_busy(a)) return; /* the node's step in progress ends first */
  if (p->active && (!a->need_image || p->have_image) && (!a->need_joints || p->have_joints)) run_step(a);
}

void core_app_try_step(core_app *a) { maybe_complete(a); }

static void on_camera(const lcm_recv_buf_t *rbuf, const char *channel, void *user) {
  core_app *a = user;
  process_log_put(a->record, channel, rbuf->data, rbuf->data_size, rbuf->recv_utime);
  idra_image_t m;
  int rc = idra_msg_decode_image(rbuf->data, rbuf->data_size, &a->limits, &m);
  idra_msg_count(&a->counters, rc);
  if (rc != IDRA_MSG_OK) return;
  const cfg_sensor *s = &a->cfg.robot.sensors[a->camera_sensor];
  if (m.width != s->width || m.height != s->height || (m.channels != 3 && m.channels != 1)) {
    a->counters.dropped++;
    idra_image_t_decode_cleanup(&m);
    return;
  }
  if (!seq_accepted(a, m.seq, m.session)) {
    idra_image_t_decode_cleanup(&m);
    return;
  }
  sensor_arrived(a, m.seq, m.session, m.utime);
  if (a->cur.have_image) idra_image_t_decode_cleanup(&a->cur.image);
  a->cur.image = m;
  a->cur.have_image = 1;
  a->cur.utime = m.utime;
  maybe_complete(a);
}

static void on_joints(const lcm_recv_buf_t *rbuf, const char *channel, void *user) {
  core_app *a = user;
  process_log_put(a->record, channel, rbuf->data, rbuf->data_size, rbuf->recv_utime);
  idra_joint_state_t m;
  int rc = idra_msg_decode_joint_state(rbuf->data, rbuf->data_size, &a->limits, &m);
  idra_msg_count(&a->counters, rc);
  if (rc != IDRA_MSG_OK) return;
  const cfg_sensor *s = &a->cfg.robot.sensors[a->joint_sensor];
  double q[CFG_MAX_JOINTS];
  int ok = 1;
  for (int j = 0; j < s->n_joints && ok; j++) {
    int found = 0;
    for (int k = 0; k < m.num_joints; k++)
      if (!strcmp(m.name[k], s->joints[j]) && m.position[k] == m.position[k] && m.position[k] > -100 &&
          m.position[k] < 100)
        q[j] = m.position[k], found = 1;
    ok = found;
  }
  int64_t seq = m.seq, session = m.session, utime = m.utime;
  idra_joint_state_t_decode_cleanup(&m);
  if (!ok) {
    a->counters.dropped++;
    return;
  }
  if (!seq_accepted(a, seq, session)) return;
  sensor_arrived(a, seq, session, utime);
  memcpy(a->cur.joints, q, sizeof q);
  a->cur.have_joints = 1;
  maybe_complete(a);
}

void core_app_feed(core_app *a, const char *channel, const void *data, size_t size, int64_t utime) {
  lcm_recv_buf_t rbuf = {.data = (void *)data, .data_size = (uint32_t)size, .recv_utime = utime, .lcm = a->lcm};
  if (a->need_image && !strcmp(channel, a->chan_camera)) on_camera(&rbuf, channel, a);
  else if (a->need_joints && !strcmp(channel, a->chan_joints)) on_joints(&rbuf, channel, a);
}

static int add_set(core_options *o, const char *arg) {
  if (o->n_sets == CFG_MAX_SETS - 1) return fprintf(stderr, "idra-core: more than %d --set\n", CFG_MAX_SETS - 1), -1;
  o->sets[o->n_sets++] = arg;
  return 1;
}

int core_options_parse(core_options *o, int code, const char *arg) {
  char *end;
  switch (code) {
  case 'r': o->robot = arg; return 1;
  case 'n': o->net = arg; return 1;
  case 'S': return add_set(o, arg);
  case 's': o->state = arg; return 1;
  case 'm': {
    int m;
    if (key_name_value(engine_mode_names, arg, &m) == 0) o->mode = (engine_mode)m;
    else return fprintf(stderr, "idra-core: --mode '%s': auto, train-net, train-motor, run or random\n", arg), -1;
    return 1;
  }
  case 'N':
    errno = 0;
    o->steps = strtoll(arg, &end, 10);
    if (!*arg || *end || errno || o->steps < 1) return fprintf(stderr, "idra-core: --steps '%s' is not a positive integer\n", arg), -1;
    return 1;
  case 'e': {
    errno = 0;
    long v = strtol(arg, &end, 10);
    if (!*arg || *end || errno || v < 0) return fprintf(stderr, "idra-core: --seed '%s' is not a number >= 0\n", arg), -1;
    snprintf(o->seed_set, sizeof o->seed_set, "net.seed=%ld", v);
    return add_set(o, o->seed_set);
  }
  case 'q': o->quiet = 1; return 1;
  case 'O': o->overwrite_state = 1; return 1;
  default: return 0;
  }
}

int core_app_load(core_app *a, engine_sizes *sz) {
  ini_errors errs = {0};
  if (cfg_load(&a->cfg, a->opt.robot, a->opt.net, a->opt.sets, a->opt.n_sets, &errs)) {
    ini_errors_print(&errs, stderr);
    fprintf(stderr, "idra-core: %zu problem(s) in the configuration; nothing started\n", errs.count);
    ini_errors_free(&errs);
    cfg_free(&a->cfg);
    return 2;
  }
  ini_errors_free(&errs);
  char why[512];
  /* the robot's URL is checked here, so --check refuses what the run would */
  if (idra_lcm_url_check(a->cfg.robot.lcm_url, a->opt.allow_network || a->cfg.robot.allow_network, why, sizeof why)) {
    const ini_entry *e = ini_doc_entry(&a->cfg.robot_doc, "robot", "", "lcm_url");
    fprintf(stderr, "%s:%d: [robot] lcm_url: %s%s\n", e ? e->file : a->cfg.robot.file, e ? e->line : 0, why,
            strstr(why, "--allow-network") ? " or the robot key allow_network = true" : "");
    cfg_free(&a->cfg);
    return 2;
  }
  if (engine_sizes_get(&a->cfg, sz, why, sizeof why)) {
    fprintf(stderr, "%s: %s\n", a->cfg.net.file, why);
    cfg_free(&a->cfg);
    return 2;
  }
  return 0;
}

static int prev_exists(const core_app *a) { return a->opt.state && access(a->prev_path, F_OK) == 0; }

/* Loads state.bin.prev into the engine; once it is in, a state.bin that is
 * there (refused) is renamed state.bin.refused. */
static int load_prev(core_app *a, void **saved, size_t *size, char *why, size_t n) {
  char aside[sizeof a->state_path + 16];
  snprintf(aside, sizeof aside, "%s.refused", a->state_path);
  if (atomic_file_read(a->prev_path, 1u << 30, saved, size, why)) return -1;
  if (engine_load(&a->eng, *saved, *size, why, n)) {
    free(*saved);
    *saved = NULL;
    return -1;
  }
  if (access(a->state_path, F_OK) == 0 && rename(a->state_path, aside) == 0)
    fprintf(stderr, "idra-core: kept the refused %s as %s\n", a->state_path, aside);
  fprintf(stderr, "idra-core: falling back to %s\n", a->prev_path);
  return 0;
}

int core_app_prepare(core_app *a) {
  /* Saved state decides what auto does: the agent trains what is missing (net, then motor), then runs. */
  char why[512];
  void *saved = NULL;
  size_t saved_size = 0;
  if (a->opt.state) {
    if (mkdir(a->opt.state, 0777) && errno != EEXIST)
      return fprintf(stderr, "idra-core: cannot create %s: %s\n", a->opt.state, strerror(errno)), 1;
    struct stat st;
    if (stat(a->opt.state, &st) != 0 || !S_ISDIR(st.st_mode)) /* every save would fail in a file's place */
      return fprintf(stderr, "idra-core: --state %s: not a folder\n", a->opt.state), 2;
    snprintf(a->state_path, sizeof a->state_path, "%s/state.bin", a->opt.state);
    snprintf(a->prev_path, sizeof a->prev_path, "%s.prev", a->state_path);
    int orphans = atomic_file_clean(a->state_path, why); /* what a save cut short left */
    if (orphans > 0) fprintf(stderr, "idra-core: removed %d temporary file(s) of an interrupted save\n", orphans);
    if (access(a->state_path, F_OK) == 0 && atomic_file_read(a->state_path, 1u << 30, &saved, &saved_size, why)) {
      if (!prev_exists(a)) return fprintf(stderr, "idra-core: %s: %s\n", a->state_path, why), 1;
      fprintf(stderr, "idra-core: %s: %s\n", a->state_path, why);
      saved = NULL; /* the engine below tries .prev */
    }
  }
  /* how trained state.bin is: no save replaces it with less (--overwrite-state) */
  a->on_disk_known = saved && idra_agent_blob_rank(saved, saved_size, &a->on_disk) == IDRA_OK;
  if (engine_init(&a->eng, &a->cfg, why, sizeof why)) return fprintf(stderr, "idra-core: %s\n", why), 2;
  /* a node's part first: its state holds motor clusters for its own behaviors only (core_node_prepare places
   * it again once loaded, with the loaded training phases) */
  const int node = a->opt.node ? placement_node(&a->cfg.net, a->opt.node) : -1;
  if (node >= 0 && engine_place(&a->eng, node, why, sizeof why))
    return fprintf(stderr, "idra-core: --node %s: %s\n", a->opt.node, why), 2;
  const char *loaded = a->state_path;
  if (saved && engine_load(&a->eng, saved, saved_size, why, sizeof why)) {
    fprintf(stderr, "idra-core: refusing %s: %s\n", a->state_path, why);
    free(saved);
    saved = NULL;
    if (!prev_exists(a)) {
      engine_free(&a->eng);
      cfg_free(&a->cfg);
      return 1;
    }
  }
  if (!saved && prev_exists(a)) {
    /* state.bin missing or refused: the previous good state, said so; the
     * refused file is kept aside, so the next save links no bad .prev */
    if (load_prev(a, &saved, &saved_size, why, sizeof why)) {
      fprintf(stderr, "idra-core: refusing %s.prev too: %s\n", a->state_path, why);
      engine_free(&a->eng);
      cfg_free(&a->cfg);
      return 1;
    }
    a->on_disk_known = access(a->state_path, F_OK) == 0; /* a refused state.bin went aside */
    loaded = a->prev_path;
  }
  if (saved && a->opt.mode == ENGINE_TRAIN_NET && engine_net_trained(&a->eng)) {
    /* a training cut short resumes; a trained network is replaced only on request */
    free(saved);
    saved = NULL;
    engine_free(&a->eng);
    if (!a->opt.overwrite_state) {
      fprintf(stderr, "idra-core: %s holds a trained network: --mode train-net trains a new one over it only with "
              "--overwrite-state\n", loaded);
      cfg_free(&a->cfg);
      return 2;
    }
    if (engine_init(&a->eng, &a->cfg, why, sizeof why)) return fprintf(stderr, "idra-core: %s\n", why), 2;
    fprintf(stderr, "idra-core: training a new network over %s (--overwrite-state)\n", loaded);
  }
  if (saved) {
    free(saved);
    char resume[64] = "";
    if (engine_mode_get(&a->eng) == ENGINE_TRAIN_NET)
      snprintf(resume, sizeof resume, ", net training resumes at %d%%", (int)(engine_progress(&a->eng) * 100));
    if (!a->opt.quiet)
      fprintf(stderr, "idra-core: loaded %s (%llu steps learned%s)\n", loaded, (unsigned long long)engine_steps(&a->eng), resume);
  } else if (a->opt.mode == ENGINE_RUN || a->opt.mode == ENGINE_TRAIN_MOTOR || a->opt.mode == ENGINE_RANDOM) {
    fprintf(stderr, "idra-core: --mode %s needs a saved state (--state DIR with DIR/state.bin)\n",
            a->opt.mode == ENGINE_RUN ? "run" : a->opt.mode == ENGINE_RANDOM ? "random" : "train-motor");
    return 2;
  }
  int rc = core_node_prepare(a); /* --node: this process runs its node's part */
  if (rc) return rc;
  int have = engine_mode_get(&a->eng);
  if ((a->opt.mode == ENGINE_RUN || a->opt.mode == ENGINE_RANDOM) && !engine_net_trained(&a->eng)) {
    fprintf(stderr, "idra-core: %s holds an untrained network; run --mode train-net first\n", a->state_path);
    return 1;
  }
  if (a->opt.mode == ENGINE_RUN && have != ENGINE_RUN) {
    fprintf(stderr, "idra-core: %s has no motor clusters yet; run --mode train-motor first\n", a->state_path);
    return 1;
  }
  if (a->opt.mode == ENGINE_TRAIN_MOTOR && have != ENGINE_TRAIN_MOTOR) {
    fprintf(stderr, "idra-core: %s: nothing to train in train-motor (%s)\n", a->state_path,
            have == ENGINE_TRAIN_NET ? "the network is untrained: run --mode train-net first" : "the motor is trained");
    return 1;
  }
  if (a->opt.mode == ENGINE_RANDOM && engine_set_random(&a->eng, why, sizeof why))
    return fprintf(stderr, "idra-core: %s\n", why), 1;
  a->mode = engine_mode_get(&a->eng);
  a->last_pct = -10;
  return 0;
}

void core_app_attach(core_app *a, lcm_t *lcm, lcm_eventlog_t *outlog) {
  a->lcm = lcm, a->outlog = outlog;
  a->limits = idra_msg_default_limits();
  a->camera_sensor = a->joint_sensor = -1;
  const cfg_robot *r = &a->cfg.robot;
  for (int k = 0; k < IDRA_FILTER_KIND_COUNT; k++) {
    int fi = a->eng.filter_of_kind[k];
    if (fi < 0 || !(a->eng.ag.sense_filters >> k & 1u)) continue; /* a node reads what its part needs */
    int s = r->filters[fi].sensor;
    if (r->sensors[s].type == CFG_SENSOR_CAMERA) a->need_image = 1, a->camera_sensor = s;
    else a->need_joints = 1, a->joint_sensor = s;
  }
  for (int s = 0; s < r->n_sensors; s++) {
    const cfg_sensor *x = &r->sensors[s];
    if (x->type == CFG_SENSOR_CAMERA && s == a->camera_sensor)
      snprintf(a->chan_camera, sizeof a->chan_camera, "%s%s", r->prefix, x->channel);
    if (x->type == CFG_SENSOR_JOINT_STATE && (s == a->joint_sensor || a->joint_sensor < 0))
      snprintf(a->chan_joints, sizeof a->chan_joints, "%s%s", r->prefix, x->channel), a->joint_sensor = s;
  }
  /* The gaze needs the head joints only as the robot reports them; it runs on the camera's steps. */
  if (a->node.index >= 0) snprintf(a->chan_status, sizeof a->chan_status, "%sSTATUS_%s", r->prefix, a->opt.node);
  else snprintf(a->chan_status, sizeof a->chan_status, "%sSTATUS", r->prefix);
  for (int b = 0; b < r->n_behaviors; b++)
    snprintf(r->behaviors[b].kind == PARAM_BEHAVIOR_GAZE ? a->chan_joint_cmd : a->chan_motor_cmd, 96, "%s%s", r->prefix,
             r->behaviors[b].channel);
  if (a->need_image) a->subs[0] = lcm_subscribe(lcm, a->chan_camera, on_camera, a);
  if (a->need_joints) a->subs[1] = lcm_subscribe(lcm, a->chan_joints, on_joints, a);
}

void core_app_detach(core_app *a) {
  for (int i = 0; i < 2; i++)
    if (a->subs[i]) lcm_unsubscribe(a->lcm, a->subs[i]), a->subs[i] = NULL;
}

void core_app_poll(core_app *a) {
  if (a->cur.active && elapsed_ms(&a->cur.started) > a->cfg.robot.sensor_timeout_ms) {
    a->incomplete++;
    core_pending_clear(&a->cur);
  }
}

int core_app_finish(core_app *a, int interrupted) {
  /* the last save is what the run leaves behind: its failure fails the run */
  int lost = !a->training_failed && core_app_save(a, interrupted ? "on exit" : "at the end") != 0;
  if (!a->opt.quiet && a->eng.n_dynamic) {
    const idra_motor *m = &a->eng.ag.motor;
    for (uint32_t b = 0; b < m->params.n_behaviors; b++) {
      if (m->params.behaviors[b].kind != IDRA_MOTOR_DYNAMIC || !idra_motor_here(m, b)) continue;
      const idra_behavior *t = &m->slots[b].table;
      fprintf(stderr, "idra-core: [behavior %s]: %u states seen, %u movements, picks best %u untried %u new %u, %u still movements\n",
              a->cfg.net.behaviors[b].name, t->n_states_seen, t->n_movements, t->picks[IDRA_PICK_BEST], t->picks[IDRA_PICK_UNTRIED], t->picks[IDRA_PICK_NEW],
              m->slots[b].stills);
    }
  }
  if (!a->opt.quiet)
    fprintf(stderr,
            "idra-core: %lld steps, %llu messages accepted, %llu dropped (malformed), %lld stale, %lld beyond the seq "
            "window, %lld incomplete sets\n",
            a->steps_done, (unsigned long long)a->counters.accepted, (unsigned long long)a->counters.dropped, (long long)a->stale,
            (long long)a->out_of_window, (long long)a->incomplete);
  core_node_summary(a);
  if (lost) fprintf(stderr, "idra-core: the final save failed: exit 1\n");
  return a->fatal || lost ? 1 : 0;
}

void core_app_free(core_app *a) {
  core_pending_clear(&a->cur);
  free(a->times);
  a->times = NULL, a->n_times = a->cap_times = 0;
  core_node_free(a);
  free(a->cached_cmd);
  a->cached_cmd = NULL;
  engine_free(&a->eng);
  cfg_free(&a->cfg);
}

volatile sig_atomic_t core_stop_signal, core_save_signal;
static void on_stop(int sig) {
  (void)sig;
  core_stop_signal = 1;
}
static void on_usr1(int sig) {
  (void)sig;
  core_save_signal = 1;
}

void core_signals_install(void) {
  struct sigaction sa;
  memset(&sa, 0, sizeof sa);
  sa.sa_handler = on_stop;
  sigaction(SIGINT, &sa, NULL);
  sigaction(SIGTERM, &sa, NULL);
  sa.sa_handler = on_usr1;
  sigaction(SIGUSR1, &sa, NULL);
  signal(SIGPIPE, SIG_IGN);
}
