/* What `idra-core --check` and `--dot` print about a bound configuration. */
#ifndef IDRA_CORE_REPORT_NET_H
#define IDRA_CORE_REPORT_NET_H

#include <stdio.h>

#include "config.h"
#include "engine.h"

/* The network: layers, modules with their inputs, links and sizes, the
 * behaviors and the memory; checks the arena fits [net] arena_mb. Returns
 * the exit status (0 bound, 2 does not fit). */
int report_net_check(const cfg_all *cfg, const engine_sizes *sz, FILE *out, FILE *err);

/* The network as a Graphviz digraph (filters, instincts, modules, behaviors). Returns 0. */
int report_net_dot(const cfg_all *cfg, FILE *out);

#endif
