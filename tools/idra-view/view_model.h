/* What idra-view shows, kept from the messages as they come (live or from
 * a log): the last camera frame, the filter's map of it, the gaze and hand
 * trails (ground truth), per module the signals, category count, largest
 * activations and the winning category's weight, the strip-chart history of
 * the output module and the dynamic behavior's table size and pick mix.
 * Plain C, no drawing: view_compose draws a model. */
#ifndef IDRA_VIEW_MODEL_H
#define IDRA_VIEW_MODEL_H
#include <stddef.h>
#include <stdint.h>

#include "view_filter.h"

#ifdef __cplusplus
extern "C" {
#endif

#define VIEW_TRAIL 200     /* gaze and hand points kept */
#define VIEW_HISTORY 300   /* steps of strip chart and pick mix */
#define VIEW_TOP 5         /* activations shown per module */
#define VIEW_MODULES 16
#define VIEW_PEERS 16      /* other nodes of a placed net shown */
#define VIEW_MAX_PIXELS (1024 * 768)

typedef struct view_module {
  char name[32];
  float phylogenetic, ontogenetic, relevant;
  int categories;
  int n_top, top_index[VIEW_TOP];
  float top_value[VIEW_TOP];
  int winner;          /* -1 = none */
  float winner_weight;
  int winner_fixed;
} view_module;

/* A ring of the last n points (x, y, z, flag). */
typedef struct view_trail {
  float p[VIEW_TRAIL][4];
  int n, head;         /* head: the next slot written */
} view_trail;

/* Why the behavior's movement of a step was picked: PICK_* or random. */
enum { VIEW_PICK_BEST = 0, VIEW_PICK_UNTRIED = 1, VIEW_PICK_NEW = 2, VIEW_PICK_RANDOM = 3, VIEW_PICK_KINDS = 4 };

typedef struct view_model {
  char prefix[40];
  /* camera */
  int have_frame, width, height;
  int64_t frame_seq;
  uint8_t *rgb;        /* width * height * 3 (owned) */
  view_filter filter;  /* the map of the last frame */
  /* ground truth */
  int have_truth;
  char board[64];
  int phase, gaze_valid, ball_in_front;
  double gaze[2], hand[3], ball_image[2];
  view_trail gaze_trail, hand_trail; /* hand: flag = high instinct at that step */
  /* status */
  int64_t seq, session;
  int mode;
  float progress;
  int n_modules;
  view_module modules[VIEW_MODULES];
  float history[3][VIEW_HISTORY]; /* output module: phylogenetic, ontogenetic, relevant */
  int8_t picks[VIEW_HISTORY];     /* VIEW_PICK_*, -1 = no dynamic behavior that step */
  int history_n, history_head;
  int states, movements;
  long long dropped_messages, stale_messages;
  /* a node of a placed net (view_model_watch_node): "" for one process */
  char status_channel[72];        /* after the prefix: STATUS or STATUS_<node> */
  char node[32], waiting_for[160];
  long long link_timeouts;
  int n_peers;
  char peer_name[VIEW_PEERS][32];
  float peer_heard_s[VIEW_PEERS]; /* -1: never heard */
  int peer_ended[VIEW_PEERS];
  /* the viewer's own counters */
  long long events, undecodable, dropped_frames;
} view_model;

/* Empty model for channels of this prefix (e.g. "IDRA_"); filter: which map
 * of the frame to show (view_filter.h). 0, or -1 out of memory. */
int view_model_init(view_model *m, const char *prefix, const view_filter_spec *filter);
void view_model_free(view_model *m);
/* Watch the status of node NAME of a placed net (<prefix>STATUS_NAME)
 * instead of the single process's <prefix>STATUS. */
void view_model_watch_node(view_model *m, const char *name);

/* Takes one message; messages of other channels are ignored. Returns 1 if
 * it was a status (a step is complete: a frame to draw), else 0. */
int view_model_event(view_model *m, const char *channel, const void *data, size_t len);

#ifdef __cplusplus
}
#endif
#endif
