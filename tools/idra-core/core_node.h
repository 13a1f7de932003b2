/* One node of a net placed on nodes (issue 16, README "Distribution"):
 * idra-core --node NAME runs the part placed on NAME and exchanges link
 * messages with the other nodes over LCM.
 *
 * Messages (lcmtypes/module_link_t.lcm, node_step_t.lcm): after stepping a
 * module the node publishes its category vector, relevant signal and
 * training phase on <prefix>LINK_<module>; the node of the phylogenetic
 * module publishes its signal on <prefix>LINK_PHYLOGENETIC after the
 * filters; every node says on <prefix>NODE_<node> when it has finished a
 * step. A node subscribes to every module it does not run (and the
 * phylogenetic signal if it does not compute it): their phases tell it, as
 * in one process, when the whole net is trained. Once it is, a step waits
 * only for the sources the node's part reads (reads[]); the others' messages
 * are counted as unread and not kept. With [net] view_node the view node
 * publishes, after its filters, each camera view another node's modules
 * read on <prefix>LINK_VIEW_<KIND> (module "view:<kind>"); such a node
 * takes the views before its modules step and reads no frames for them (a
 * node left with no sensor steps on its links).
 *
 * With [net] link_messages = node the links of a step travel in one
 * node_links_t per node on <prefix>LINKS_<node>: a node gathers what it
 * computes, sends it before its step waits for another node (which may be
 * waiting for it) and when the step ends; that last message stands for its
 * node_step_t STEPPED. With link_batch = B > 1 a finished step's links wait
 * in the node until B steps are gathered or the node is about to wait for
 * anything (a link, a sensor set, a slower node: core_node_flush): one
 * message then carries the links of several steps, each link with its own
 * seq, and says the last of them is finished. A node that runs ahead of
 * its peers (a replay) sends B times fewer datagrams; one that waits for
 * each sensor frame sends every step as it ends, as with B = 1. Its prev_seq lets a node that steps on links see a
 * step whose every message was lost: it waits for it and says so, as for a
 * link lost in a step in progress, and the producer sends it again.
 *
 * Synchronous mode ([net] link_mode = sync, the default): a node steps seq S when its
 * sensor set of S is complete (a node that reads no sensor: when a link
 * message of a new S arrives), then walks the evaluation order: a remote
 * module's values of S are written in before any later module steps, a
 * local module steps and is published at once; it waits where a link of S
 * has not arrived. Feedback links read the values of S - 1 the net kept.
 * The commands are then the bits of one process (test/core/dist_test.sh).
 *
 * Asynchronous mode (link_mode = async, the thesis's §6.2.4 "totally
 * asynchronous"): a node keeps only the newest message of each source and
 * steps at its own rate, never waiting: a sensor node on each sensor set, a
 * node that reads no sensor once for each new seq any of its sources
 * brings. A remote module's values are the newest the node has (none yet:
 * the net's initial ones), feedback links the net's last ones. A dead
 * node's values stay as they last were; the others go on.
 *
 * Link messages are buffered NODE_WINDOW steps ahead; a message of a step
 * already taken is stale, one beyond the window, of another scalar build,
 * another length or a source this node does not read is dropped; malformed
 * ones are dropped by the checked decoder; all are counted and printed at
 * exit. A step waiting link_timeout_ms ([net]) for a link, or another node
 * silent that long (nodes say READY every link_timeout_ms / 4), is reported
 * on stderr and as a WAITING node_step_t naming whom it waits for, and
 * counted; in synchronous mode the step goes on waiting. With --replay a
 * node reads the next sensor set only when every
 * other node has finished the step NODE_REPLAY_LEAD before (node_step_t), so
 * that nobody runs further ahead than the window. */
#ifndef IDRA_CORE_NODE_H
#define IDRA_CORE_NODE_H

#include <lcm/lcm.h>
#include <stdint.h>

#include "config.h"
#include "idra/net.h"
#include "lcmtypes/idra_node_links_t.h"
#include "lcmtypes/idra_status_t.h"

#define NODE_WINDOW 64                        /* steps ahead a node holds link messages for */
#define NODE_REPLAY_LEAD 16                   /* --replay: steps a node may run ahead of the slowest other node */
#define NODE_VIEWS 3                          /* camera views the view node sends: gray, saturation, spectrum */
#define NODE_SOURCES (IDRA_NET_MAX_MODULES + 1 + NODE_VIEWS) /* a link per module, the phylogenetic signal, the views */
#define NODE_PHYLO IDRA_NET_MAX_MODULES        /* the phylogenetic signal's source index */
#define NODE_VIEW(kind) (NODE_PHYLO + 1 + (int)(kind)) /* the source of filter kind `kind`'s view */
#define source_bit(s) (UINT64_C(1) << (s))    /* a source in a mask: up to 32 modules, the signal, the views */
#define ALL_SOURCES UINT64_MAX

struct core_app;
struct core_pending;

/* One buffered link message. */
typedef struct node_slot {
  int full;
  int64_t seq, session, utime;
  int64_t prev_seq; /* link_messages = node: the sender's step before seq (-1: none) */
  idra_im_phase phase;
  idra_s relevant, ontogenetic;
  idra_s *values; /* the source's output length (into core_node.store) */
} node_slot;

/* A link message this node sent, kept encoded to send again. */
typedef struct node_sent {
  uint8_t *buf;
  int len, cap;
  int64_t seq, session;
  int64_t first_seq; /* node messages: the first step it carries (a batch: seq the last) */
  uint64_t sources; /* bit s: it carries source s's values (source_bit) */
  int chan;         /* its channel: a source's LINK_ (module messages), -1: this node's LINKS_ */
} node_sent;

/* What a subscription hands its handler. */
typedef struct node_sub {
  struct core_app *app;
  int source; /* module index, NODE_PHYLO, NODE_VIEW(kind), or -1 - k for node k's node_step_t */
} node_sub;

typedef struct core_node {
  int index;                                  /* this node in the placement; -1: not placed (one process) */
  int commands;                               /* 1: this node sends the robot's commands (placement_command_node) */
  cfg_link_mode mode;                         /* [net] link_mode */
  cfg_link_messages messages;                 /* [net] link_messages */
  lcm_t *lcm;                                 /* the links' transport (borrowed) */
  int remote[NODE_SOURCES];                   /* 1: a source this node receives */
  int reads[NODE_SOURCES];                    /* 1: a remote source this node's part reads (the others only tell phases) */
  int net_trained;                            /* every module trained, as this node knew at the step's start */
  uint32_t len[NODE_SOURCES];                 /* its values per message */
  char chan[NODE_SOURCES][96];                /* <prefix>LINK_<module>, <prefix>LINK_PHYLOGENETIC, <prefix>LINK_VIEW_<KIND> */
  char done_chan[CFG_MAX_NODES][96];          /* <prefix>NODE_<node> */
  char links_chan[CFG_MAX_NODES][96];         /* <prefix>LINKS_<node> (link_messages = node) */
  node_sub subs_ctx[NODE_SOURCES + CFG_MAX_NODES];
  lcm_subscription_t *subs[NODE_SOURCES + CFG_MAX_NODES];
  node_slot slots[NODE_SOURCES][NODE_WINDOW];
  /* link_messages = node: the links not sent yet, of the finished steps of the batch ([net] link_batch)
   * and of the step in progress */
  idra_module_link_t out[NODE_SOURCES * CFG_LINK_BATCH_MAX];
  int n_out;
  uint32_t batch;                             /* [net] link_batch */
  int64_t replay_lead;                        /* --replay: steps it may run ahead of the slowest other node */
  uint32_t out_steps;                         /* finished steps in out[] */
  int64_t out_first;                          /* the first step in out[] */
  uint64_t out_sources;                       /* bit s: source s is in out[] */
  int32_t *out_values;                        /* every local module's values, a block per step of a batch */
  uint32_t out_at[NODE_SOURCES];              /* source s's place in a step's block */
  uint32_t out_block;                         /* values in a step's block */
  int n_sent;                                 /* messages of the step in progress sent so far */
  int64_t prev_sent, prev_sent_session;       /* the last step this node sent its last message of (-1: none) */
  int64_t gap_seq;                            /* a step of another node whose messages were all lost (-1: none) */
  idra_s *store;                              /* every slot's values (malloc'ed once) */
  int64_t done_seq[CFG_MAX_NODES], done_session[CFG_MAX_NODES]; /* each node's last finished step */
  int done_seen[CFG_MAX_NODES];
  int heard[CFG_MAX_NODES];                   /* a node_step_t came from node k: it is subscribed */
  int heard_all[CFG_MAX_NODES];               /* node k said it heard every other node */
  int ended[CFG_MAX_NODES];                   /* node k's sensor log is over at its step ended_seq[k] */
  int64_t ended_seq[CFG_MAX_NODES], ended_session[CFG_MAX_NODES];
  struct timespec heard_at[CFG_MAX_NODES];    /* CLOCK_MONOTONIC of node k's last message */
  int silent_reports[CFG_MAX_NODES];          /* link timeouts reported for node k's silence since it was heard */
  struct timespec said_at;                    /* this node's last node_step_t */
  int handshake_done;                         /* every other node said it heard all */
  int started;                                /* this node heard every other node: it may step */
  /* the step in progress */
  struct core_pending *pending;               /* its sensor set (malloc'ed once; empty for a node without sensors) */
  int active;
  int64_t seq, session, utime;
  uint32_t next;                              /* its position in the evaluation order */
  int phylo_in;                               /* the phylogenetic signal of it is in */
  int views_in;                               /* bit k: filter kind k's view of it is in ([net] view_node) */
  uint32_t views_out;                         /* filter kinds (bits) whose views this node sends: the view node's */
  int stepped;                                /* a step was finished */
  int64_t last_seq, last_session;             /* the last finished step */
  int64_t first_seq;                          /* the first finished step of that session */
  int waiting_source;                         /* the source the step waits for, -1: none */
  struct timespec wait_since;                 /* since when */
  int wait_reports;                           /* link timeouts reported for that wait */
  /* counts */
  int64_t links_accepted, links_malformed, links_stale, links_ahead, links_foreign, links_sent;
  int64_t links_unread;                       /* of a source this node does not read, once the net is trained: not kept */
  int64_t link_timeouts;                      /* waits and silences past link_timeout_ms, each period counted */
  int64_t link_bytes_sent, link_bytes_received; /* encoded module_link_t bytes */
  int64_t links_resent;                       /* sent again: a repeated step, or a node waiting for one */
  node_sent sent[NODE_WINDOW][NODE_SOURCES];  /* the last steps' link messages, encoded, by seq, in the order sent */
  int64_t drop_seq;                           /* IDRA_TEST_DROP_LINK: a step whose module links are not sent the first time */
} core_node;

/* Resolves --node (0, or 2 with the reason printed) and places the engine. */
int core_node_prepare(struct core_app *a);
/* Sends the links a batch holds (link_messages = node, link_batch > 1):
 * the loop calls it before it blocks, so that no peer waits for them. */
void core_node_flush(struct core_app *a);
/* Subscribes the links on lcm (the nodes' transport). */
void core_node_attach(struct core_app *a, lcm_t *lcm);
/* Steps sensor set p (moved into the node: p is left empty); before the
 * start handshake (core_node_announce) the set is dropped, counted as
 * incomplete: a lockstep robot sends the step again. */
void core_node_begin(struct core_app *a, struct core_pending *p);
/* 1 while a step waits for link messages. */
int core_node_busy(const struct core_app *a);
/* 1 when every other node has finished the step NODE_REPLAY_LEAD (with
 * link_batch = B: 4B, at most NODE_WINDOW / 2, if more) before the last one
 * this node finished (--replay reads the next sensor set only then:
 * the nodes pipeline their steps, none runs past the others' window);
 * always 1 in asynchronous mode. */
int core_node_others_done(const struct core_app *a);
/* Says READY (call it every 100 ms from the loop) until every other node
 * said it heard all, then every link_timeout_ms / 4 (it is alive): 1 when
 * this node has heard every other node. */
int core_node_announce(struct core_app *a);
/* 1 when this node has heard every other node (core_node_announce's answer, without saying anything). */
int core_node_started(struct core_app *a);
/* Reports, counts and says (WAITING) a step that has waited link_timeout_ms
 * for a link message, and another node silent that long, once a period. */
void core_node_poll(struct core_app *a);
/* The robot repeated the last step (a lockstep robot does when no command
 * came, e.g. while a node restarted): sends that step's link messages and
 * STEPPED again, so that a node that lost them, or restarted and loaded its
 * saved part, can step it. (A node whose step waits link_timeout_ms for a
 * link says WAITING; its producer sends that message again too, while it
 * holds it: its last NODE_WINDOW steps.) */
void core_node_repeat(struct core_app *a);
/* Says the sensor log is over (after the node's last step). */
void core_node_end(struct core_app *a);
/* 1 when a node that reads no sensor has finished the step a sensor node
 * ended at (a replay is over for it). */
int core_node_all_ended(const struct core_app *a);
/* What the status says of the placed net: the other nodes as last heard
 * (peers, CFG_MAX_NODES at most; names borrowed from the configuration),
 * what the step in progress waits for ("" for nothing) and the link
 * timeouts. Returns the number of peers (0 for one process). */
int core_node_peers(const struct core_app *a, idra_peer_status_t *peers, char *waiting, size_t size,
                    int64_t *link_timeouts);
/* The counts at exit, one line. */
void core_node_summary(const struct core_app *a);
/* The counts as one JSON object (idra-core --stats FILE): steps, link
 * messages and bytes sent and received, drops, timeouts. 0 or -1. */
int core_node_write_stats(const struct core_app *a, const char *path);
void core_node_free(struct core_app *a);

#endif
