/* Placement of a net on nodes (distribution, DESIGN.md §8): which node runs
 * each Intentional Module, the phylogenetic module and the behaviors. A net
 * file places its parts with a `node = NAME` key in [module], [phylogenetic]
 * and [behavior] sections; a net with no node key is not placed and runs in
 * one process, as before. A module's node also computes the filters it
 * reads; the phylogenetic module's node those of its instincts. With
 * [net] view_node = NAME the node NAME computes the camera's views
 * (placement_camera_view) for every other node whose modules read them and
 * sends them as link messages: those nodes read no frames for them (a
 * phylogenetic module elsewhere still filters its own).
 *
 * Rules (placement_resolve, every break reported as file:line: [section]
 * node: what is wrong): once one part is placed every part is (each module,
 * the phylogenetic module when the net has a [phylogenetic] section, every
 * behavior); node names are non-empty words. Behaviors may run on different
 * nodes (each dynamic behavior has its own generator); the robot's command
 * of a step comes from one node (placement_command_node), as one process
 * sends one. A key given twice in one
 * section is the INI reader's duplicate error, so nothing is placed twice.
 * Every link then has a producer on some node, and sizes agree because the
 * whole net is still checked as one (the library's idra_net_validate). */
#ifndef IDRA_CORE_PLACEMENT_H
#define IDRA_CORE_PLACEMENT_H

#include <stdio.h>

#include "idra/filters.h"

#include "ini_doc.h"

struct cfg_net;
struct cfg_all;

/* Resolves the node keys of net (read from doc) into net->placement. */
void placement_resolve(struct cfg_net *net, ini_doc *doc, ini_errors *errs);

/* Index of node name in the placement, or -1. */
int placement_node(const struct cfg_net *net, const char *name);

/* The node that sends the step's command: the one process's choice
 * (core_app_answer) is the first dynamic behavior's movement, else the
 * gaze's target (the last gaze behavior's), so the node of that behavior. */
int placement_command_node(const struct cfg_all *cfg);

/* The filter kinds (bits) whose views [net] view_node sends the nodes that
 * read them (gray, saturation, spectrum: the camera's vectors), so that they
 * need no frames; not the joint vector nor the viewers' RGB. core_node.h's
 * NODE_VIEWS sources are these kinds' 0..2. */
#define PLACEMENT_CAMERA_VIEWS                                                                                  \
  ((1u << IDRA_FILTER_LOGPOLAR_GRAY) | (1u << IDRA_FILTER_LOGPOLAR_SATURATION) | (1u << IDRA_FILTER_LOGPOLAR_SPECTRUM))
static inline int placement_camera_view(int kind) { return kind >= 0 && (PLACEMENT_CAMERA_VIEWS >> kind & 1u); }

/* "a, b, c": the node names, for messages. */
void placement_node_list(const struct cfg_net *net, char *buf, size_t n);

/* --check: each node's part, the links that cross between nodes and their
 * bytes per step (vector values and signals as the link messages carry them). */
void placement_report(const struct cfg_all *cfg, FILE *out);

#endif
