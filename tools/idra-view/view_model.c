#include "view_model.h"

#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "idra_msgs.h"

int view_model_init(view_model *m, const char *prefix, const view_filter_spec *filter) {
  memset(m, 0, sizeof *m);
  snprintf(m->prefix, sizeof m->prefix, "%s", prefix);
  snprintf(m->status_channel, sizeof m->status_channel, "STATUS");
  m->filter.spec = *filter;
  m->rgb = malloc(VIEW_MAX_PIXELS * 3);
  return m->rgb ? 0 : -1;
}

void view_model_watch_node(view_model *m, const char *name) {
  snprintf(m->status_channel, sizeof m->status_channel, "STATUS_%s", name);
}

void view_model_free(view_model *m) {
  free(m->rgb);
  m->rgb = NULL;
  view_filter_free(&m->filter);
}

static void trail_add(view_trail *t, float x, float y, float z, float flag) {
  float *p = t->p[t->head];
  p[0] = x, p[1] = y, p[2] = z, p[3] = flag;
  t->head = (t->head + 1) % VIEW_TRAIL;
  if (t->n < VIEW_TRAIL) t->n++;
}

/* The channel's name after the prefix, or NULL for another prefix. */
static const char *suffix(const view_model *m, const char *channel) {
  size_t n = strlen(m->prefix);
  return strncmp(channel, m->prefix, n) ? NULL : channel + n;
}

static void take_image(view_model *m, const idra_image_t *im) {
  if ((long)im->width * im->height > VIEW_MAX_PIXELS) return;
  for (int y = 0; y < im->height; y++) {
    const uint8_t *row = im->data + (size_t)y * (size_t)im->row_stride;
    uint8_t *out = m->rgb + (size_t)y * (size_t)im->width * 3;
    for (int x = 0; x < im->width; x++)
      for (int c = 0; c < 3; c++) out[3 * x + c] = im->channels == 3 ? row[3 * x + c] : row[x];
  }
  m->width = im->width, m->height = im->height, m->have_frame = 1, m->frame_seq = im->seq;
  view_filter_frame(&m->filter, m->rgb, m->width, m->height);
}

static void take_truth(view_model *m, const idra_sim_truth_t *t) {
  snprintf(m->board, sizeof m->board, "%s", t->board);
  m->phase = t->phase, m->gaze_valid = t->gaze_valid;
  m->ball_in_front = t->ball_in_front;
  memcpy(m->gaze, t->gaze, sizeof m->gaze);
  memcpy(m->hand, t->hand, sizeof m->hand);
  memcpy(m->ball_image, t->ball_image, sizeof m->ball_image);
  if (t->gaze_valid) trail_add(&m->gaze_trail, (float)t->gaze[0], (float)t->gaze[1], 0, 0);
  m->have_truth = 1;
}

/* The largest VIEW_TOP activations, largest first. */
static void top_activations(view_module *v, const idra_im_status_t *s) {
  v->n_top = 0;
  for (int k = 0; k < s->num_categories; k++) {
    int at = v->n_top < VIEW_TOP ? v->n_top++ : VIEW_TOP;
    while (at > 0 && s->activation[k] > v->top_value[at - 1]) {
      if (at < VIEW_TOP) v->top_value[at] = v->top_value[at - 1], v->top_index[at] = v->top_index[at - 1];
      at--;
    }
    if (at < VIEW_TOP) v->top_value[at] = s->activation[k], v->top_index[at] = k;
  }
}

static void take_status(view_model *m, const idra_status_t *s) {
  m->seq = s->seq, m->session = s->session;
  m->mode = s->mode, m->progress = s->training_progress;
  m->n_modules = s->num_modules < VIEW_MODULES ? s->num_modules : VIEW_MODULES;
  for (int i = 0; i < m->n_modules; i++) {
    const idra_im_status_t *x = &s->modules[i];
    view_module *v = &m->modules[i];
    snprintf(v->name, sizeof v->name, "%s", x->name);
    v->phylogenetic = x->phylogenetic, v->ontogenetic = x->ontogenetic, v->relevant = x->relevant;
    v->categories = x->num_categories;
    top_activations(v, x);
    v->winner = x->winner, v->winner_weight = x->winner_weight, v->winner_fixed = x->winner_fixed;
  }
  m->states = s->behavior_states, m->movements = s->behavior_movements;
  m->dropped_messages = s->dropped_messages, m->stale_messages = s->stale_messages;
  snprintf(m->node, sizeof m->node, "%s", s->node);
  snprintf(m->waiting_for, sizeof m->waiting_for, "%s", s->waiting_for);
  m->link_timeouts = s->link_timeouts;
  m->n_peers = s->num_peers < VIEW_PEERS ? s->num_peers : VIEW_PEERS;
  for (int k = 0; k < m->n_peers; k++) {
    snprintf(m->peer_name[k], sizeof m->peer_name[k], "%s", s->peers[k].name);
    m->peer_heard_s[k] = s->peers[k].last_heard_s, m->peer_ended[k] = s->peers[k].ended;
  }
  const view_module *out = m->n_modules ? &m->modules[m->n_modules - 1] : NULL;
  int h = m->history_head;
  m->history[0][h] = out ? out->phylogenetic : 0;
  m->history[1][h] = out ? out->ontogenetic : 0;
  m->history[2][h] = out ? out->relevant : 0;
  m->picks[h] = (int8_t)(m->movements == 0 && m->states == 0 ? -1
                         : s->behavior_pick >= 0 && s->behavior_pick_kind >= 0 && s->behavior_pick_kind < VIEW_PICK_RANDOM
                             ? s->behavior_pick_kind
                             : VIEW_PICK_RANDOM);
  m->history_head = (h + 1) % VIEW_HISTORY;
  if (m->history_n < VIEW_HISTORY) m->history_n++;
  /* the hand at this step, marked when the instinct was high (DESIGN §7: > 0.8) */
  if (m->have_truth && m->states + m->movements > 0)
    trail_add(&m->hand_trail, (float)m->hand[0], (float)m->hand[1], (float)m->hand[2],
              out && out->phylogenetic > 0.8f ? 1.0f : 0.0f);
}

int view_model_event(view_model *m, const char *channel, const void *data, size_t len) {
  const char *name = suffix(m, channel);
  if (!name) return 0;
  idra_msg_limits lim = idra_msg_default_limits();
  m->events++;
  if (!strcmp(name, "CAMERA")) {
    idra_image_t x;
    if (idra_msg_decode_image(data, len, &lim, &x) != IDRA_MSG_OK) return m->undecodable++, 0;
    take_image(m, &x);
    idra_image_t_decode_cleanup(&x);
  } else if (!strcmp(name, "SIM_TRUTH")) {
    idra_sim_truth_t x;
    if (idra_msg_decode_sim_truth(data, len, &lim, &x) != IDRA_MSG_OK) return m->undecodable++, 0;
    take_truth(m, &x);
    idra_sim_truth_t_decode_cleanup(&x);
  } else if (!strcmp(name, m->status_channel)) {
    idra_status_t x;
    if (idra_msg_decode_status(data, len, &lim, &x) != IDRA_MSG_OK) return m->undecodable++, 0;
    take_status(m, &x);
    idra_status_t_decode_cleanup(&x);
    return 1;
  }
  return 0;
}
