/* Placement of a net on nodes (distribution, DESIGN.md §8): which node runs
 * each Intentional Module, the phylogenetic module and the behaviors. A net
 * file places its parts with a `node = NAME` key in [module], [phylogenetic]
 * and [behavior] sections; a net with no node key is not placed and runs in
 * one process, as before. A module's node also computes the filters it
 * reads; the phylogenetic module's node those of its instincts.
 *
 * Rules (placement_resolve, every break reported as file:line: [section]
 * node: what is wrong): once one part is placed every part is (each module,
 * the phylogenetic module when the net has a [phylogenetic] section, every
 * behavior); all behaviors are on one node (they share the Motor System's
 * generator); node names are non-empty words. A key given twice in one
 * section is the INI reader's duplicate error, so nothing is placed twice.
 * Every link then has a producer on some node, and sizes agree because the
 * whole net is still checked as one (the library's idra_net_validate). */
#ifndef IDRA_CORE_PLACEMENT_H
#define IDRA_CORE_PLACEMENT_H

#include <stdio.h>

#include "ini_doc.h"

struct cfg_net;
struct cfg_all;

/* Resolves the node keys of net (read from doc) into net->placement. */
void placement_resolve(struct cfg_net *net, ini_doc *doc, ini_errors *errs);

/* Index of node name in the placement, or -1. */
int placement_node(const struct cfg_net *net, const char *name);

/* "a, b, c": the node names, for messages. */
void placement_node_list(const struct cfg_net *net, char *buf, size_t n);

/* --check: each node's part, the links that cross between nodes and their
 * bytes per step (vector values and signals as the link messages carry them). */
void placement_report(const struct cfg_all *cfg, FILE *out);

#endif
