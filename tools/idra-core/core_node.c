/* A node of a placed net: link messages in and out, synchronous stepping
 * (core_node.h). */
#define _POSIX_C_SOURCE 200809L
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

#include "core_app.h"
#include "placement.h"

PROCESS_LOG_DEFINE_PUBLISH(idra_node_step_t)

#if IDRA_SCALAR_FIXED
#define LINK_SCALAR IDRA_MODULE_LINK_T_SCALAR_FIXED
#else
#define LINK_SCALAR IDRA_MODULE_LINK_T_SCALAR_FLOAT
#endif

/* The raw bits of a scalar and back: a link carries exactly what the sender computed. */
static int32_t bits_of(idra_s v) {
  int32_t b;
  memcpy(&b, &v, sizeof b);
  return b;
}
static idra_s scalar_of(int32_t b) {
  idra_s v;
  memcpy(&v, &b, sizeof v);
  return v;
}

static int local_module(const core_app *a, uint32_t i) { return (int)(a->eng.ag.net.local >> i & 1u); }

_Static_assert(PLACEMENT_CAMERA_VIEWS == (1u << NODE_VIEWS) - 1u, "the view sources are filter kinds 0..NODE_VIEWS-1");

/* The camera views a node may send ([net] view_node): their names in link messages and channels. */
static const char *const view_label[NODE_VIEWS] = {"view:gray", "view:saturation", "view:spectrum"};
static const char *const view_channel[NODE_VIEWS] = {"VIEW_GRAY", "VIEW_SATURATION", "VIEW_SPECTRUM"};
static int is_view(int s) { return s >= NODE_VIEW(0) && s < NODE_SOURCES; }

/* What a link message of source s names as its module: the module's name, "" for the phylogenetic
 * signal, view_label[] for a view. */
static const char *source_label(const core_app *a, int s) {
  return s == NODE_PHYLO ? "" : is_view(s) ? view_label[s - NODE_VIEW(0)] : a->cfg.net.modules[s].name;
}

/* The remote sources this node's part reads: its modules' vector, feedback
 * and signal links; where the behaviors run, the network's output module
 * and a behavior's state module; the phylogenetic signal (every module
 * learns with it, the behaviors take it as reward). A source it does not
 * read still tells its training phase: the node waits for it until the
 * whole net is trained, then steps without it (core_node.h). */
static void find_reads(core_app *a) {
  core_node *n = &a->node;
  const idra_agent *ag = &a->eng.ag;
  n->reads[NODE_PHYLO] = n->remote[NODE_PHYLO];
  for (uint32_t i = 0; i < ag->net.n_modules; i++) {
    if (!local_module(a, i)) continue;
    const idra_net_module_desc *d = &ag->modules[i];
    for (uint32_t k = 0; k < d->n_inputs; k++)
      if (d->inputs[k].from == IDRA_NET_FROM_MODULE) n->reads[d->inputs[k].index] = 1;
    for (uint32_t k = 0; k < d->n_signals; k++) n->reads[d->signals[k].module] = 1;
  }
  if (ag->motor.local) { /* some behavior steps here */
    n->reads[ag->net.output] = 1;
    for (uint32_t b = 0; b < ag->motor.params.n_behaviors; b++)
      if (idra_motor_here(&ag->motor, b) && ag->motor.params.behaviors[b].kind == IDRA_MOTOR_DYNAMIC &&
          ag->motor.params.behaviors[b].state_source == IDRA_STATE_MODULE)
        n->reads[ag->motor.params.behaviors[b].state_module] = 1;
  }
  for (int v = 0; v < NODE_VIEWS; v++) n->reads[NODE_VIEW(v)] = n->remote[NODE_VIEW(v)]; /* received for its part */
  for (int s = 0; s < NODE_SOURCES; s++) n->reads[s] &= n->remote[s];
}

int core_node_prepare(core_app *a) {
  core_node *n = &a->node;
  const cfg_net *net = &a->cfg.net;
  n->index = -1;
  n->mode = net->link_mode;
  n->messages = net->link_messages;
  n->batch = net->link_batch; /* above 1 only with node messages (placement_resolve) */
  /* --replay: a peer says its steps a batch at a time; room for four of them (two left the scale bench's
   * faster node idle 10 % of its time), within half the window a node holds links for */
  const int64_t batches = 4 * (int64_t)n->batch < NODE_WINDOW / 2 ? 4 * (int64_t)n->batch : NODE_WINDOW / 2;
  n->replay_lead = NODE_REPLAY_LEAD > batches ? NODE_REPLAY_LEAD : batches;
  n->prev_sent = n->gap_seq = -1;
  const char *drop = getenv("IDRA_TEST_DROP_LINK");
  n->drop_seq = drop && *drop ? strtoll(drop, NULL, 10) : -1;
  if (!a->opt.node) return 0;
  n->index = placement_node(net, a->opt.node);
  if (n->index < 0) return fprintf(stderr, "idra-core: --node %s: not a node of the net\n", a->opt.node), 2;
  char why[256];
  if (engine_place(&a->eng, n->index, why, sizeof why)) return fprintf(stderr, "idra-core: --node %s: %s\n", a->opt.node, why), 2;
  n->commands = placement_command_node(&a->cfg) == n->index;
  size_t values = 0, local = 0;
  for (int i = 0; i < net->n_modules; i++) {
    n->remote[i] = net->placement.module_node[i] != n->index;
    n->len[i] = net->modules[i].p.kmeans.max_clusters;
    snprintf(n->chan[i], sizeof n->chan[i], "%sLINK_%s", a->cfg.robot.prefix, net->modules[i].name);
    if (n->remote[i]) values += n->len[i];
    else n->out_at[i] = (uint32_t)local, local += n->len[i];
  }
  n->remote[NODE_PHYLO] = net->placement.phylogenetic_node != n->index;
  snprintf(n->chan[NODE_PHYLO], sizeof n->chan[NODE_PHYLO], "%sLINK_PHYLOGENETIC", a->cfg.robot.prefix);
  /* the camera views: received if this node's part reads them from the view node, sent by the view node */
  const idra_agent_placement mine = engine_placement(&a->eng, n->index);
  n->views_out = mine.filters_out;
  for (int v = 0; v < NODE_VIEWS; v++) {
    const int s = NODE_VIEW(v);
    snprintf(n->chan[s], sizeof n->chan[s], "%sLINK_%s", a->cfg.robot.prefix, view_channel[v]);
    n->len[s] = idra_agent_view_len(&a->eng.ag, (uint32_t)v);
    n->remote[s] = (int)(mine.filters_in >> v & 1u);
    if (n->remote[s]) values += n->len[s];
    if (n->views_out >> v & 1u) n->out_at[s] = (uint32_t)local, local += n->len[s];
  }
  for (int k = 0; k < net->placement.n_nodes; k++) {
    snprintf(n->done_chan[k], sizeof n->done_chan[k], "%sNODE_%s", a->cfg.robot.prefix, net->placement.nodes[k]);
    snprintf(n->links_chan[k], sizeof n->links_chan[k], "%sLINKS_%s", a->cfg.robot.prefix, net->placement.nodes[k]);
  }
  find_reads(a);
  n->store = calloc(values * NODE_WINDOW + 1, sizeof(idra_s));
  n->out_block = (uint32_t)local;
  n->out_values = calloc(local * n->batch + 1, sizeof(int32_t));
  n->pending = calloc(1, sizeof *n->pending);
  if (!n->store || !n->out_values || !n->pending) return fprintf(stderr, "idra-core: out of memory\n"), 1;
  idra_s *at = n->store;
  for (int s = 0; s < NODE_SOURCES; s++)
    if (n->remote[s] && s != NODE_PHYLO)
      for (int w = 0; w < NODE_WINDOW; w++) n->slots[s][w].values = at, at += n->len[s];
  return 0;
}

static void on_link(const lcm_recv_buf_t *rbuf, const char *channel, void *user);
static void on_links(const lcm_recv_buf_t *rbuf, const char *channel, void *user);
static void on_done(const lcm_recv_buf_t *rbuf, const char *channel, void *user);

static int node_messages(const core_node *n) { return n->messages == CFG_LINK_MESSAGES_NODE; }

void core_node_attach(core_app *a, lcm_t *lcm) {
  core_node *n = &a->node;
  n->lcm = lcm;
  int k = 0;
  for (int d = 0; node_messages(n) && d < a->cfg.net.placement.n_nodes; d++) {
    if (d == n->index) continue;
    n->subs_ctx[k] = (node_sub){a, -1 - d};
    n->subs[k] = lcm_subscribe(lcm, n->links_chan[d], on_links, &n->subs_ctx[k]);
    k++;
  }
  for (int s = 0; !node_messages(n) && s < NODE_SOURCES; s++) {
    if (!n->remote[s] || (s < NODE_PHYLO && s >= a->cfg.net.n_modules)) continue;
    n->subs_ctx[k] = (node_sub){a, s};
    n->subs[k] = lcm_subscribe(lcm, n->chan[s], on_link, &n->subs_ctx[k]);
    k++;
  }
  for (int d = 0; d < a->cfg.net.placement.n_nodes; d++) {
    if (d == n->index) continue;
    n->subs_ctx[k] = (node_sub){a, -1 - d};
    n->subs[k] = lcm_subscribe(lcm, n->done_chan[d], on_done, &n->subs_ctx[k]);
    k++;
  }
  /* LCM drops what a subscription has queued beyond its capacity (30 by default) without a word; a node
   * busy with a step while another runs NODE_REPLAY_LEAD steps ahead must keep them all (a node's
   * messages of a step: one per source at most, and its last) */
  for (int j = 0; j < k; j++)
    if (n->subs[j]) lcm_subscription_set_queue_capacity(n->subs[j], NODE_WINDOW * (NODE_SOURCES + 1));
}

static void say(core_app *a, int8_t state, int64_t seq);

/* The slot of step seq in a NODE_WINDOW ring (seq may be negative). */
static int window_index(int64_t seq) { return (int)(((seq % NODE_WINDOW) + NODE_WINDOW) % NODE_WINDOW); }

/* Keeps an encoded message of the step in progress (to send again for a
 * repeated step or a node waiting for it) and sends it on channel chan (a
 * source's LINK_, or -1: this node's LINKS_); fills *k's buffer by encode. */
typedef int (*encode_fn)(void *buf, int size, const void *msg);
static int encode_module_link(void *buf, int size, const void *msg) {
  return idra_module_link_t_encode(buf, 0, size, msg);
}
static int encode_node_links(void *buf, int size, const void *msg) {
  return idra_node_links_t_encode(buf, 0, size, msg);
}

/* The channel of a kept message: source chan's LINK_, or (-1) this node's LINKS_. */
static const char *sent_channel(const core_node *n, int chan) { return chan >= 0 ? n->chan[chan] : n->links_chan[n->index]; }

static void send_kept(core_app *a, int size, encode_fn encode, const void *msg, uint64_t sources, int chan) {
  core_node *n = &a->node;
  if (n->n_sent >= NODE_SOURCES) return; /* not reached: at most a message per source and a step's last */
  node_sent *k = &n->sent[window_index(n->seq)][n->n_sent++];
  k->len = 0;
  if (size > k->cap) {
    uint8_t *buf = realloc(k->buf, (size_t)size);
    if (!buf) return;
    k->buf = buf, k->cap = size;
  }
  if (encode(k->buf, size, msg) != size) return;
  k->len = size, k->seq = n->seq, k->session = n->session, k->sources = sources, k->chan = chan;
  k->first_seq = chan < 0 && n->n_out ? n->out_first : n->seq;
  if ((sources & ~source_bit(NODE_PHYLO)) && k->first_seq <= n->drop_seq && n->drop_seq <= n->seq) {
    /* fault injection for the tests: the message that carries step drop_seq is lost once */
    fprintf(stderr, "idra-core: node %s: IDRA_TEST_DROP_LINK: step %lld's %s not sent (steps %lld-%lld)\n",
            a->opt.node, (long long)n->drop_seq, sent_channel(n, chan), (long long)k->first_seq, (long long)n->seq);
    n->drop_seq = -1;
    return;
  }
  if (process_log_publish(n->lcm, a->record, sent_channel(n, chan), k->buf, (size_t)size) == 0)
    n->links_sent++, n->link_bytes_sent += size;
}

/* Sends what the node has gathered (link_messages = node): the finished
 * steps of a batch and what the step in progress has, before the step waits
 * for another node; when a step ends (stepped: it is the message's last
 * step), once the batch is full or the node is about to wait. prev_seq is
 * the node's step before the first one the message carries. */
static void flush_links(core_app *a, int stepped) {
  core_node *n = &a->node;
  const int64_t prev = n->prev_sent >= 0 && n->prev_sent_session == n->session ? n->prev_sent : -1;
  idra_node_links_t m = {.utime = n->utime, .seq = n->seq, .session = n->session,
                         .node = (char *)a->cfg.net.placement.nodes[n->index], .prev_seq = prev,
                         .stepped = (int8_t)stepped, .num_links = n->n_out, .links = n->out};
  send_kept(a, idra_node_links_t_encoded_size(&m), encode_node_links, &m, n->out_sources, -1);
  n->n_out = 0, n->out_sources = 0, n->out_steps = 0;
  /* the last step it finished is sent: the next message's steps come after it */
  if (stepped || n->stepped) n->prev_sent = stepped ? n->seq : n->last_seq, n->prev_sent_session = n->session;
}

void core_node_flush(core_app *a) {
  core_node *n = &a->node;
  if (n->index >= 0 && node_messages(n) && !n->active && n->out_steps) flush_links(a, 1);
}

static void publish_link(core_app *a, int source, const idra_s *values, uint32_t len, idra_s relevant,
                         idra_s ontogenetic, idra_im_phase phase) {
  core_node *n = &a->node;
  int32_t *raw = n->out_values + (source == NODE_PHYLO ? 0 : n->out_steps * n->out_block + n->out_at[source]);
  for (uint32_t k = 0; k < len; k++) raw[k] = bits_of(values[k]);
  idra_module_link_t m = {.utime = n->utime, .seq = n->seq, .session = n->session,
                          .node = (char *)a->cfg.net.placement.nodes[n->index],
                          .module = (char *)source_label(a, source),
                          .phase = (int8_t)phase, .scalar = LINK_SCALAR, .relevant = bits_of(relevant),
                          .ontogenetic = bits_of(ontogenetic),
                          .num_values = (int32_t)len, .values = raw};
  if (node_messages(n)) { /* sent with the others at the next flush */
    if (!n->n_out) n->out_first = n->seq;
    n->out[n->n_out++] = m;
    n->out_sources |= source_bit(source);
    return;
  }
  send_kept(a, idra_module_link_t_encoded_size(&m), encode_module_link, &m, source_bit(source), source);
}

/* Sends again the messages of (seq, session) this node still holds that carry a source in mask
 * (ALL_SOURCES: every one). */
static void resend(core_app *a, uint64_t mask, int64_t seq, int64_t session) {
  core_node *n = &a->node;
  /* a batch is kept under its last step: it may be up to link_batch - 1 steps after seq */
  for (uint32_t later = 0; later < n->batch; later++)
    for (int j = 0; j < NODE_SOURCES; j++) {
      const node_sent *k = &n->sent[window_index(seq + later)][j];
      if (k->len > 0 && k->first_seq <= seq && k->seq == seq + later && k->session == session &&
          (mask == ALL_SOURCES || (k->sources & mask)) &&
          process_log_publish(n->lcm, a->record, sent_channel(n, k->chan), k->buf, (size_t)k->len) == 0)
        n->links_resent++;
    }
}

void core_node_repeat(core_app *a) {
  core_node *n = &a->node;
  if (!n->stepped) return;
  resend(a, ALL_SOURCES, n->last_seq, n->last_session); /* node messages: the last one says stepped */
  if (!node_messages(n)) say(a, IDRA_NODE_STEP_T_STATE_STEPPED, n->last_seq);
}

static int async_links(const core_node *n) { return n->mode == CFG_LINKS_ASYNC; }

/* The buffered message of source s for the step in progress (async: the
 * newest one, kept in slot 0), or NULL. */
static node_slot *slot_of_step(core_node *n, int s) {
  if (async_links(n)) return n->slots[s][0].full ? &n->slots[s][0] : NULL;
  node_slot *x = &n->slots[s][window_index(n->seq)];
  return x->full && x->seq == n->seq && x->session == n->session ? x : NULL;
}

static double ms_since(const struct timespec *t0) {
  struct timespec t;
  clock_gettime(CLOCK_MONOTONIC, &t);
  return (double)(t.tv_sec - t0->tv_sec) * 1e3 + (double)(t.tv_nsec - t0->tv_nsec) / 1e6;
}

/* Publishes this node's node_step_t. */
static void say_waiting(core_app *a, int8_t state, int64_t seq, const char *waiting_for);

static int others_heard(const core_app *a) {
  int h = 0;
  for (int k = 0; k < a->cfg.net.placement.n_nodes; k++) h += k != a->node.index && a->node.heard[k];
  return h;
}

static void say_waiting(core_app *a, int8_t state, int64_t seq, const char *waiting_for) {
  core_node *n = &a->node;
  clock_gettime(CLOCK_MONOTONIC, &n->said_at);
  idra_node_step_t d = {.utime = state == IDRA_NODE_STEP_T_STATE_READY ? 0 : n->utime, .seq = seq,
                        .session = state == IDRA_NODE_STEP_T_STATE_WAITING && n->active ? n->session : n->last_session,
                        .node = (char *)a->cfg.net.placement.nodes[n->index],
                        .state = state, .nodes_heard = others_heard(a), .waiting_for = (char *)waiting_for};
  publish_idra_node_step_t(n->lcm, a->record, n->done_chan[n->index], &d);
}

static void say(core_app *a, int8_t state, int64_t seq) {
  say_waiting(a, state, seq, "");
}

int core_node_started(core_app *a) {
  core_node *n = &a->node;
  n->started |= others_heard(a) == a->cfg.net.placement.n_nodes - 1;
  return n->started;
}

int core_node_announce(core_app *a) {
  core_node *n = &a->node;
  int all_said = 1;
  for (int k = 0; k < a->cfg.net.placement.n_nodes; k++) all_said &= k == n->index || n->heard_all[k];
  n->handshake_done |= all_said;
  if (!all_said || ms_since(&n->said_at) >= a->cfg.net.link_timeout_ms / 4.0) say(a, IDRA_NODE_STEP_T_STATE_READY, -1);
  return core_node_started(a);
}

/* "[module im1] of node eye", "the phylogenetic signal of node eye". */
static void source_name(const core_app *a, int s, char *buf, size_t size) {
  const cfg_placement *p = &a->cfg.net.placement;
  if (s == NODE_PHYLO) snprintf(buf, size, "the phylogenetic signal of node %s", p->nodes[p->phylogenetic_node]);
  else if (is_view(s)) snprintf(buf, size, "the %s of node %s", source_label(a, s), p->nodes[p->view_node]);
  else snprintf(buf, size, "[module %s] of node %s", a->cfg.net.modules[s].name, p->nodes[p->module_node[s]]);
}

/* The step waits for source s (a new wait starts the clock). */
static void wait_for(core_node *n, int s) {
  if (n->waiting_source == s) return;
  n->waiting_source = s, n->wait_reports = 0;
  clock_gettime(CLOCK_MONOTONIC, &n->wait_since);
}

/* Source s's message for the step in progress, in *x: 1 when the step must
 * wait for it (sync, not in yet). Sync consumes the message; async reads the
 * newest and keeps it for the next steps (NULL before the first one: the
 * module's values stay the net's initial ones). */
static int must_wait(core_app *a, int s, node_slot **x) {
  core_node *n = &a->node;
  *x = slot_of_step(n, s);
  if (async_links(n)) return 0;
  if (!*x) {
    /* what another node may be waiting for, before this one waits: links, and finished steps (a node
     * without modules sends none, but the others may wait for it to say it is not behind) */
    if (n->n_out || n->out_steps) flush_links(a, 0);
    return wait_for(n, s), 1;
  }
  (*x)->full = 0; /* its values stay readable until the slot is written again, after this step */
  return 0;
}

void core_node_poll(core_app *a) {
  core_node *n = &a->node;
  const double limit = a->cfg.net.link_timeout_ms;
  char what[160], line[320];
  const int64_t waiting_seq = n->active ? n->seq : n->gap_seq;
  if ((n->active || n->gap_seq >= 0) && n->waiting_source >= 0 &&
      ms_since(&n->wait_since) >= limit * (n->wait_reports + 1)) {
    n->wait_reports++, n->link_timeouts++;
    source_name(a, n->waiting_source, what, sizeof what);
    snprintf(line, sizeof line, "%s", what);
    fprintf(stderr, "idra-core: node %s: step %lld has waited %.0f ms for %s (link timeout %lld)\n", a->opt.node,
            (long long)waiting_seq, ms_since(&n->wait_since), what, (long long)n->link_timeouts);
    say_waiting(a, IDRA_NODE_STEP_T_STATE_WAITING, waiting_seq, line);
  }
  for (int k = 0; n->handshake_done && k < a->cfg.net.placement.n_nodes; k++) {
    if (k == n->index || !n->heard[k] || n->ended[k]) continue;
    const double age = ms_since(&n->heard_at[k]);
    if (age < limit * (n->silent_reports[k] + 1)) continue;
    n->silent_reports[k]++, n->link_timeouts++;
    snprintf(line, sizeof line, "node %s", a->cfg.net.placement.nodes[k]);
    fprintf(stderr, "idra-core: node %s: node %s silent for %.0f ms (link timeout %lld)\n", a->opt.node,
            a->cfg.net.placement.nodes[k], age, (long long)n->link_timeouts);
    say_waiting(a, IDRA_NODE_STEP_T_STATE_WAITING, n->active ? n->seq : n->last_seq, line);
  }
}

void core_node_end(core_app *a) {
  core_node_flush(a);
  /* said three times, 20 ms apart: a receiver busy at the end of a log may lose one datagram, and the
   * nodes that step on this one's links end only when they hear it */
  for (int i = 0; i < 3; i++) {
    if (i) nanosleep(&(struct timespec){0, 20 * 1000 * 1000}, NULL);
    say(a, IDRA_NODE_STEP_T_STATE_ENDED, a->node.stepped ? a->node.last_seq : -1);
  }
}

int core_node_all_ended(const core_app *a) {
  const core_node *n = &a->node;
  if (n->active) return 0;
  /* the sensor nodes read one log in step with each other: they end at the same step (async: this node
   * takes the newest and may skip that one; messages come in order, so it has taken every one before) */
  for (int k = 0; k < a->cfg.net.placement.n_nodes; k++)
    if (k != n->index && n->ended[k] &&
        (n->ended_seq[k] < 0 || async_links(n) ||
         (n->stepped && n->last_session == n->ended_session[k] && n->last_seq >= n->ended_seq[k])))
      return 1;
  return 0;
}

static void start(core_app *a, int64_t seq, int64_t session, int64_t utime) {
  core_node *n = &a->node;
  n->net_trained = idra_net_trained(&a->eng.ag.net);
  if (a->keep_times) clock_gettime(CLOCK_MONOTONIC, &a->step_began);
  n->active = 1, n->seq = seq, n->session = session, n->utime = utime;
  n->next = 0, n->phylo_in = 0, n->views_in = 0, n->waiting_source = -1;
  n->n_sent = 0, n->gap_seq = -1; /* out[] may hold the batch's finished steps */
}

/* The step in progress ends unstepped (dropped, or nothing to step on): the next one comes after it. */
static void leave_step(core_node *n) {
  n->active = 0, n->stepped = 1, n->last_seq = n->seq, n->last_session = n->session;
}

/* A step ends: the behaviors placed here, then the answer (commands, status) and the node's "done". */
static void finish(core_app *a) {
  core_node *n = &a->node;
  engine_output out;
  char why[256] = "";
  n->active = 0;
  if (!n->stepped || n->session != n->last_session) n->first_seq = n->seq; /* a session's first step */
  n->stepped = 1, n->last_seq = n->seq, n->last_session = n->session;
  if (engine_act(&a->eng, &out, why, sizeof why)) {
    fprintf(stderr, "idra-core: step %lld dropped: %s\n", (long long)n->seq, why);
    a->counters.dropped++;
    core_pending_clear(n->pending);
  } else {
    n->pending->seq = n->seq, n->pending->session = n->session, n->pending->utime = n->utime;
    core_app_answer(a, n->pending, &out, why);
  }
  if (!node_messages(n)) say(a, IDRA_NODE_STEP_T_STATE_STEPPED, n->seq);
  else if (++n->out_steps >= n->batch) flush_links(a, 1);
}

/* The earliest buffered step after the last one finished (a node that reads
 * no sensor steps on its links; async: the newest message not stepped on,
 * once per seq whichever source brings it first); 0 when there is none. */
static int next_linked_step(core_node *n, int64_t *seq, int64_t *session, int64_t *utime) {
  int found = 0;
  if (async_links(n)) {
    for (int s = 0; s < NODE_SOURCES; s++) {
      const node_slot *x = &n->slots[s][0];
      if (!n->remote[s] || !x->full || (n->stepped && x->session == n->last_session && x->seq <= n->last_seq)) continue;
      if (!found || x->seq > *seq) *seq = x->seq, *session = x->session, *utime = x->utime, found = 1;
    }
    return found;
  }
  const node_slot *first = NULL;
  int first_source = -1;
  for (int s = 0; s < NODE_SOURCES; s++)
    for (int w = 0; n->remote[s] && w < NODE_WINDOW; w++) {
      const node_slot *x = &n->slots[s][w];
      if (!x->full || (n->stepped && x->session == n->last_session && x->seq <= n->last_seq)) continue;
      if (!found || x->seq < *seq)
        *seq = x->seq, *session = x->session, *utime = x->utime, found = 1, first = x, first_source = s;
    }
  /* node messages: every message of the sender's step before it was lost; that step comes first (asked
   * for by WAITING, as a lost link of a step in progress) */
  if (found && node_messages(n) && n->stepped && first->session == n->last_session && first->prev_seq > n->last_seq) {
    n->gap_seq = first->prev_seq; /* of this node's session: say_waiting names it */
    wait_for(n, first_source);
    return 0;
  }
  return found;
}

/* The views of this step from the view node, before any module reads them: 1 when every one this node
 * reads is in, 0 when the step waits for one, -1 when one has never come (async). */
static int take_views(core_app *a) {
  core_node *n = &a->node;
  for (int v = 0; v < NODE_VIEWS; v++) {
    const int s = NODE_VIEW(v);
    node_slot *x;
    if (!n->reads[s] || (n->views_in >> v & 1)) continue;
    if (must_wait(a, s, &x)) return 0;
    if (!x) return -1;
    if (idra_agent_view_set(&a->eng.ag, (uint32_t)v, x->values, n->len[s]) != IDRA_OK)
      n->links_foreign++; /* checked on arrival (its length): not reached */
    n->views_in |= 1 << v;
  }
  return 1;
}

/* Walks the evaluation order as far as the links of this step allow. */
static void advance(core_app *a) {
  core_node *n = &a->node;
  const idra_net *net = &a->eng.ag.net;
  char why[256];
  for (;;) {
    if (!n->active) {
      int64_t seq = 0, session = 0, utime = 0;
      if (a->need_image || a->need_joints || !next_linked_step(n, &seq, &session, &utime)) break;
      start(a, seq, session, utime);
      memset(n->pending, 0, sizeof *n->pending);
      if (engine_sense(&a->eng, NULL, NULL, why, sizeof why)) {
        fprintf(stderr, "idra-core: step %lld dropped: %s\n", (long long)seq, why);
        leave_step(n);
        continue;
      }
    }
    if (n->remote[NODE_PHYLO] && !n->phylo_in) {
      node_slot *x;
      if (must_wait(a, NODE_PHYLO, &x)) return;
      if (x) idra_agent_phylogenetic_set(&a->eng.ag, x->relevant);
      n->phylo_in = 1;
    }
    const int views = take_views(a);
    if (views == 0) return;
    if (views < 0) { /* async, before the view's first message: nothing to step the modules on */
      a->incomplete++;
      leave_step(n);
      continue;
    }
    while (n->next < net->n_modules) {
      const uint32_t i = net->order[n->next];
      if (local_module(a, i)) {
        if (engine_step_module(&a->eng, i, why, sizeof why)) {
          fprintf(stderr, "idra-core: step %lld: %s\n", (long long)n->seq, why);
          a->fatal = a->stop = 1;
          return;
        }
        const idra_im *im = &net->modules[i];
        publish_link(a, (int)i, im->activations, n->len[i], im->relevant, im->ontogenetic_signal, im->phase);
      } else if (n->reads[i] || !n->net_trained) {
        node_slot *x;
        if (must_wait(a, (int)i, &x)) return;
        if (x && idra_agent_link_set(&a->eng.ag, i, x->values, n->len[i], x->relevant, x->ontogenetic, x->phase) !=
                     IDRA_OK)
          n->links_foreign++; /* checked on arrival: not reached */
      }
      n->next++;
    }
    finish(a);
    if (a->stop) return;
    core_app_try_step(a); /* a sensor set that completed meanwhile */
  }
}

void core_node_begin(core_app *a, core_pending *p) {
  core_node *n = &a->node;
  if (!n->started) { /* a peer may not be subscribed yet: its links would be lost */
    a->incomplete++;
    core_pending_clear(p);
    return;
  }
  core_pending_clear(n->pending);
  *n->pending = *p; /* the frame stays with the node until the step ends */
  memset(p, 0, sizeof *p);
  start(a, n->pending->seq, n->pending->session, n->pending->utime);
  char why[256];
  if (engine_sense(&a->eng, core_pending_image(n->pending), a->need_joints ? n->pending->joints : NULL, why,
                   sizeof why)) {
    fprintf(stderr, "idra-core: step %lld dropped: %s\n", (long long)n->seq, why);
    a->counters.dropped++;
    core_pending_clear(n->pending);
    leave_step(n);
    return;
  }
  if (!n->remote[NODE_PHYLO]) {
    idra_s ph;
    idra_agent_signals(&a->eng.ag, &ph, NULL);
    publish_link(a, NODE_PHYLO, NULL, 0, ph, 0, IDRA_IM_TRAINED);
  }
  for (int v = 0; v < NODE_VIEWS; v++) /* the view node: the camera views the others read instead of frames */
    if (n->views_out >> v & 1u) {
      const idra_filter_view *fv = &a->eng.ag.views[v];
      publish_link(a, NODE_VIEW(v), fv->data, (uint32_t)fv->len, 0, 0, IDRA_IM_TRAINED);
    }
  advance(a);
}

/* Keeps message m in slot x. */
static void store_link(node_slot *x, const idra_module_link_t *m, int64_t prev_seq) {
  x->full = 1, x->seq = m->seq, x->session = m->session, x->utime = m->utime, x->prev_seq = prev_seq;
  x->phase = (idra_im_phase)m->phase;
  x->relevant = scalar_of(m->relevant);
  x->ontogenetic = scalar_of(m->ontogenetic);
  for (int32_t k = 0; k < m->num_values; k++) x->values[k] = scalar_of(m->values[k]);
}

/* Takes source s's message m into its slot: 1 if it is the source's
 * (scalar build, length), counted as accepted, stale or ahead; 0 and
 * counted as foreign if not, or as unread (not kept) if this node does not
 * read the source and the net is trained. */
static int take_link(core_node *n, int s, const idra_module_link_t *m, int64_t prev_seq) {
  if (!n->reads[s] && n->net_trained) { /* its phase is known: nothing of it is used */
    n->links_unread++;
    return 0;
  }
  if (m->scalar != LINK_SCALAR || (uint32_t)m->num_values != (s == NODE_PHYLO ? 0 : n->len[s])) {
    n->links_foreign++;
    return 0;
  }
  const int64_t seq = m->seq, session = m->session;
  const int same = n->stepped && session == n->last_session;
  if (async_links(n)) {
    /* the newest of each source; an older one or a repeat of it is stale */
    node_slot *x = &n->slots[s][0];
    if (x->full && x->session == session && seq <= x->seq) n->links_stale++;
    else store_link(x, m, prev_seq), n->links_accepted++;
  } else if (same && seq <= n->last_seq) {
    n->links_stale++;
  } else if (same && seq > n->last_seq + NODE_WINDOW) {
    n->links_ahead++;
  } else {
    node_slot *x = &n->slots[s][window_index(seq)];
    if (x->full && x->seq == seq && x->session == session) {
      n->links_stale++; /* a repeat */
    } else {
      store_link(x, m, prev_seq);
      n->links_accepted++;
    }
  }
  return 1;
}

static void on_link(const lcm_recv_buf_t *rbuf, const char *channel, void *user) {
  const node_sub *ctx = user;
  core_app *a = ctx->app;
  core_node *n = &a->node;
  const int s = ctx->source;
  process_log_put(a->record, channel, rbuf->data, rbuf->data_size, rbuf->recv_utime);
  idra_module_link_t m;
  n->link_bytes_received += rbuf->data_size;
  if (idra_msg_decode_module_link(rbuf->data, rbuf->data_size, &a->limits, &m) != IDRA_MSG_OK) {
    n->links_malformed++;
    return;
  }
  int ok = !strcmp(m.module, source_label(a, s));
  if (!ok) n->links_foreign++;
  else ok = take_link(n, s, &m, -1);
  idra_module_link_t_decode_cleanup(&m);
  if (ok) advance(a);
}

/* Node k was heard from (any of its messages). */
static void heard_from(core_node *n, int k) {
  n->heard[k] = 1, n->silent_reports[k] = 0;
  clock_gettime(CLOCK_MONOTONIC, &n->heard_at[k]);
}

/* Node k has finished step seq of session (node_step_t STEPPED, or its last node_links_t of the step). */
static void stepped_at(core_node *n, int k, int64_t seq, int64_t session) {
  if (!n->done_seen[k] || session != n->done_session[k] || seq > n->done_seq[k])
    n->done_seen[k] = 1, n->done_seq[k] = seq, n->done_session[k] = session;
}

/* The source a link of node k's node_links_t is, or -1 if k does not compute it. */
static int source_of(const core_app *a, int k, const char *module) {
  const cfg_net *net = &a->cfg.net;
  if (!module[0]) return net->placement.phylogenetic_node == k ? NODE_PHYLO : -1;
  for (int v = 0; v < NODE_VIEWS; v++)
    if (!strcmp(module, view_label[v])) return net->placement.view_node == k ? NODE_VIEW(v) : -1;
  for (int i = 0; i < net->n_modules; i++)
    if (!strcmp(net->modules[i].name, module)) return net->placement.module_node[i] == k ? i : -1;
  return -1;
}

static void on_links(const lcm_recv_buf_t *rbuf, const char *channel, void *user) {
  const node_sub *ctx = user;
  core_app *a = ctx->app;
  core_node *n = &a->node;
  const int k = -1 - ctx->source;
  process_log_put(a->record, channel, rbuf->data, rbuf->data_size, rbuf->recv_utime);
  idra_node_links_t m;
  n->link_bytes_received += rbuf->data_size;
  if (idra_msg_decode_node_links(rbuf->data, rbuf->data_size, &a->limits, &m) != IDRA_MSG_OK) {
    n->links_malformed++;
    return;
  }
  int any = 0;
  if (strcmp(m.node, a->cfg.net.placement.nodes[k])) {
    n->links_foreign++;
  } else {
    heard_from(n, k);
    /* a batch: the links of steps after prev_seq, in order, the last one m.seq; each step's previous
     * step is the one before it in the message */
    int64_t prev = m.prev_seq, step = m.prev_seq;
    for (int32_t j = 0; j < m.num_links; j++) {
      const idra_module_link_t *l = &m.links[j];
      if (l->seq > step) prev = step, step = l->seq;
      const int in_order = l->session == m.session && l->seq == step && l->seq <= m.seq;
      const int s = in_order ? source_of(a, k, l->module) : -1;
      if (s < 0 || !n->remote[s]) n->links_foreign++;
      else any |= take_link(n, s, l, prev);
    }
    /* a node steps in seq order: one that is in step m.seq has finished (or skipped) every step before */
    stepped_at(n, k, m.stepped ? m.seq : m.seq - 1, m.session);
  }
  idra_node_links_t_decode_cleanup(&m);
  if (any) advance(a);
}

static void on_done(const lcm_recv_buf_t *rbuf, const char *channel, void *user) {
  const node_sub *ctx = user;
  core_app *a = ctx->app;
  core_node *n = &a->node;
  process_log_put(a->record, channel, rbuf->data, rbuf->data_size, rbuf->recv_utime);
  idra_node_step_t m;
  if (idra_msg_decode_node_step(rbuf->data, rbuf->data_size, &a->limits, &m) != IDRA_MSG_OK) {
    n->links_malformed++;
    return;
  }
  const int k = -1 - ctx->source;
  if (!strcmp(m.node, a->cfg.net.placement.nodes[k])) {
    heard_from(n, k);
    n->heard_all[k] |= m.nodes_heard >= a->cfg.net.placement.n_nodes - 1;
    /* a peer still in the start handshake hears this node at once, not at its next announcement */
    if (m.state == IDRA_NODE_STEP_T_STATE_READY && !n->heard_all[k]) say(a, IDRA_NODE_STEP_T_STATE_READY, -1);
    if (m.state == IDRA_NODE_STEP_T_STATE_STEPPED) stepped_at(n, k, m.seq, m.session);
    if (m.state == IDRA_NODE_STEP_T_STATE_ENDED)
      n->ended[k] = 1, n->ended_seq[k] = m.seq, n->ended_session[k] = m.session;
    if (m.state == IDRA_NODE_STEP_T_STATE_WAITING && m.waiting_for[0]) { /* for a message of mine it lost? */
      char mine[160];
      for (int s = 0; s < NODE_SOURCES; s++) {
        if (n->remote[s] || (s < NODE_PHYLO && s >= a->cfg.net.n_modules)) continue;
        source_name(a, s, mine, sizeof mine);
        if (!strcmp(mine, m.waiting_for)) resend(a, source_bit(s), m.seq, m.session);
      }
    }
  } else {
    n->links_foreign++;
  }
  idra_node_step_t_decode_cleanup(&m);
}

int core_node_busy(const core_app *a) { return a->node.active; }

int core_node_others_done(const core_app *a) {
  const core_node *n = &a->node;
  if (!n->stepped || async_links(n)) return 1; /* async: nobody waits for anybody */
  const int64_t lead = n->replay_lead;
  for (int k = 0; k < a->cfg.net.placement.n_nodes; k++)
    if (k != n->index && n->last_seq - n->first_seq >= lead &&
        !(n->done_seen[k] && n->done_session[k] == n->last_session && n->done_seq[k] >= n->last_seq - lead))
      return 0;
  return 1;
}

int core_node_peers(const core_app *a, idra_peer_status_t *peers, char *waiting, size_t size, int64_t *link_timeouts) {
  const core_node *n = &a->node;
  waiting[0] = '\0';
  *link_timeouts = n->link_timeouts;
  if (n->index < 0) return 0;
  if ((n->active || n->gap_seq >= 0) && n->waiting_source >= 0) source_name(a, n->waiting_source, waiting, size);
  int k = 0;
  for (int d = 0; d < a->cfg.net.placement.n_nodes; d++) {
    if (d == n->index) continue;
    peers[k].name = (char *)a->cfg.net.placement.nodes[d];
    peers[k].last_heard_s = n->heard[d] ? (float)(ms_since(&n->heard_at[d]) / 1e3) : -1.0f;
    peers[k].ended = (int8_t)n->ended[d];
    k++;
  }
  return k;
}

void core_node_summary(const core_app *a) {
  const core_node *n = &a->node;
  if (n->index < 0 || a->opt.quiet) return;
  fprintf(stderr,
          "idra-core: node %s: %lld link messages sent (%lld sent again), %lld accepted, %lld "
          "malformed, %lld stale, %lld beyond the window, %lld foreign (other source, length or scalar build), "
          "%lld not read (of a module this node does not use, once trained)\n",
          a->opt.node, (long long)n->links_sent, (long long)n->links_resent, (long long)n->links_accepted,
          (long long)n->links_malformed, (long long)n->links_stale, (long long)n->links_ahead,
          (long long)n->links_foreign, (long long)n->links_unread);
  fprintf(stderr, "idra-core: node %s: %lld link timeout(s)", a->opt.node, (long long)n->link_timeouts);
  for (int k = 0; k < a->cfg.net.placement.n_nodes; k++)
    if (k != n->index) {
      if (n->heard[k]) fprintf(stderr, "; node %s last heard %.1f s ago%s", a->cfg.net.placement.nodes[k],
                               ms_since(&n->heard_at[k]) / 1e3, n->ended[k] ? " (ended)" : "");
      else fprintf(stderr, "; node %s never heard", a->cfg.net.placement.nodes[k]);
    }
  fputc('\n', stderr);
}

int core_node_write_stats(const core_app *a, const char *path) {
  const core_node *n = &a->node;
  FILE *f = fopen(path, "w");
  if (!f) return -1;
  fprintf(f,
          "{\"node\": \"%s\", \"steps\": %lld, \"links_sent\": %lld, \"link_bytes_sent\": %lld, "
          "\"links_accepted\": %lld, \"link_bytes_received\": %lld, \"links_malformed\": %lld, \"links_stale\": %lld, "
          "\"links_ahead\": %lld, \"links_foreign\": %lld, \"link_timeouts\": %lld, \"links_resent\": %lld, "
          "\"links_unread\": %lld, \"stepping_s\": %.6f}\n",
          a->opt.node ? a->opt.node : "", a->steps_done, (long long)n->links_sent, (long long)n->link_bytes_sent,
          (long long)n->links_accepted, (long long)n->link_bytes_received, (long long)n->links_malformed,
          (long long)n->links_stale, (long long)n->links_ahead, (long long)n->links_foreign, (long long)n->link_timeouts,
          (long long)n->links_resent, (long long)n->links_unread,
          (double)(a->last_answer.tv_sec - a->first_answer.tv_sec) +
              (double)(a->last_answer.tv_nsec - a->first_answer.tv_nsec) / 1e9);
  return fclose(f) ? -1 : 0;
}

void core_node_free(core_app *a) {
  core_node *n = &a->node;
  if (n->pending) core_pending_clear(n->pending);
  for (int w = 0; w < NODE_WINDOW; w++)
    for (int j = 0; j < NODE_SOURCES; j++) free(n->sent[w][j].buf), n->sent[w][j] = (node_sent){0};
  free(n->pending);
  free(n->store);
  free(n->out_values);
  n->pending = NULL, n->store = NULL, n->out_values = NULL;
}
