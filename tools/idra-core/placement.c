#include "placement.h"

#include <string.h>

#include "config.h"

/* The node index of name, adding it if new; -1 when there are too many. */
static int node_index(cfg_placement *p, const char *name) {
  for (int i = 0; i < p->n_nodes; i++)
    if (!strcmp(p->nodes[i], name)) return i;
  if (p->n_nodes == CFG_MAX_NODES) return -1;
  snprintf(p->nodes[p->n_nodes], CFG_NAME_MAX, "%s", name);
  return p->n_nodes++;
}

int placement_node(const cfg_net *net, const char *name) {
  for (int i = 0; i < net->placement.n_nodes; i++)
    if (!strcmp(net->placement.nodes[i], name)) return i;
  return -1;
}

void placement_node_list(const cfg_net *net, char *buf, size_t n) {
  size_t at = 0;
  buf[0] = '\0';
  for (int i = 0; i < net->placement.n_nodes && at < n; i++)
    at += (size_t)snprintf(buf + at, n - at, "%s%s", i ? ", " : "", net->placement.nodes[i]);
}

/* Node of one part: its key's value resolved, or an error naming the section. */
static int place(cfg_net *net, ini_doc *doc, const char *kind, const char *name, const char *node, ini_errors *errs) {
  ini_section *s = ini_doc_find(doc, kind, name);
  const char *file = s ? s->file : net->file;
  int line = s ? s->line : 0;
  const ini_entry *e = ini_doc_entry(doc, kind, name, "node");
  if (e) file = e->file, line = e->line;
  if (!node[0]) {
    ini_errorf(errs, file, line, s, "node",
               "the net places its parts on nodes ([%s%s%s] is not placed): give every module, the phylogenetic "
               "module and every behavior a node",
               kind, name[0] ? " " : "", name);
    return -1;
  }
  for (const char *c = node; *c; c++)
    if (!(*c == '_' || *c == '-' || (*c >= '0' && *c <= '9') || (*c >= 'a' && *c <= 'z') || (*c >= 'A' && *c <= 'Z'))) {
      ini_errorf(errs, file, line, s, "node", "'%s': a node name is letters, digits, '_' and '-'", node);
      return -1;
    }
  int k = node_index(&net->placement, node);
  if (k < 0) ini_errorf(errs, file, line, s, "node", "more than %d nodes", CFG_MAX_NODES);
  return k;
}

void placement_resolve(cfg_net *net, ini_doc *doc, ini_errors *errs) {
  cfg_placement *p = &net->placement;
  memset(p, 0, sizeof *p);
  p->phylogenetic_node = p->view_node = -1;
  int any = net->phylogenetic_node[0] != 0;
  for (int i = 0; i < net->n_modules; i++) any |= net->modules[i].node[0] != 0;
  for (int b = 0; b < net->n_behaviors; b++) any |= net->behaviors[b].node[0] != 0;
  const ini_entry *view = ini_doc_entry(doc, "net", "", "view_node");
  if (!any) {
    if (net->view_node[0])
      ini_errorf(errs, view ? view->file : net->file, view ? view->line : 0, ini_doc_find(doc, "net", ""), "view_node",
                 "'%s': the net is not placed on nodes (one process reads the sensors itself)", net->view_node);
    return;
  }
  if (net->link_batch > 1 && net->link_messages != CFG_LINK_MESSAGES_NODE) {
    const ini_entry *e = ini_doc_entry(doc, "net", "", "link_batch");
    ini_errorf(errs, e ? e->file : net->file, e ? e->line : 0, ini_doc_find(doc, "net", ""), "link_batch",
               "%u steps a message need link_messages = node (a module's message carries one step)", net->link_batch);
  }
  for (int i = 0; i < net->n_modules; i++)
    p->module_node[i] = place(net, doc, "module", net->modules[i].name, net->modules[i].node, errs);
  if (ini_doc_find(doc, "phylogenetic", ""))
    p->phylogenetic_node = place(net, doc, "phylogenetic", "", net->phylogenetic_node, errs);
  for (int b = 0; b < net->n_behaviors; b++)
    p->behavior_node[b] = place(net, doc, "behavior", net->behaviors[b].name, net->behaviors[b].node, errs);
  /* No [phylogenetic] section: no instinct, a zero signal; its node is the first behavior's (or the first). */
  if (p->phylogenetic_node < 0) p->phylogenetic_node = net->n_behaviors > 0 && p->behavior_node[0] >= 0 ? p->behavior_node[0] : 0;
  if (net->view_node[0] && (p->view_node = placement_node(net, net->view_node)) < 0) {
    char names[CFG_MAX_NODES * (CFG_NAME_MAX + 2)];
    placement_node_list(net, names, sizeof names);
    ini_errorf(errs, view ? view->file : net->file, view ? view->line : 0, ini_doc_find(doc, "net", ""), "view_node",
               "'%s' runs no part of the net (its nodes: %s)", net->view_node, names);
  }
}

int placement_command_node(const cfg_all *cfg) {
  const cfg_net *net = &cfg->net;
  int gaze = -1;
  for (int b = 0; b < net->n_behaviors; b++) {
    if (cfg->robot.behaviors[net->behaviors[b].robot_behavior].kind != PARAM_BEHAVIOR_GAZE)
      return net->placement.behavior_node[b];
    gaze = net->placement.behavior_node[b];
  }
  return gaze;
}

/* Bytes a link message of module i carries per step beyond its header: its
 * category vector and relevant signal, 4 bytes a value. */
static size_t link_payload(const cfg_net *net, int i) { return 4 * ((size_t)net->modules[i].p.kmeans.max_clusters + 1); }

/* The robot filters (bit f) whose views node k receives from the view node: those its modules read,
 * less its phylogenetic module's (that one filters its own frames), as engine_placement places them. */
static uint64_t views_received(const cfg_all *cfg, int k) {
  const cfg_net *net = &cfg->net;
  const cfg_placement *p = &net->placement;
  if (p->view_node < 0 || k == p->view_node) return 0;
  uint64_t got = 0;
  for (int i = 0; i < net->n_modules; i++)
    for (int j = 0; p->module_node[i] == k && j < net->modules[i].n_inputs; j++) {
      const cfg_input *in = &net->modules[i].inputs[j];
      if (!in->is_module && placement_camera_view(cfg->robot.filters[in->index].kind)) got |= UINT64_C(1) << in->index;
    }
  for (int q = 0; p->phylogenetic_node == k && q < net->n_instincts; q++) {
    const int kind = cfg->robot.filters[cfg->robot.instincts[net->instincts[q]].filter].kind;
    for (int f = 0; f < cfg->robot.n_filters; f++)
      if (cfg->robot.filters[f].kind == kind) got &= ~(UINT64_C(1) << f);
  }
  return got;
}

void placement_report(const cfg_all *cfg, FILE *out) {
  const cfg_net *net = &cfg->net;
  const cfg_placement *p = &net->placement;
  if (p->n_nodes == 0) {
    fprintf(out, "placement: not placed (one process runs the whole net)\n");
    return;
  }
  fprintf(out, "placement: %d node(s), %s links, %s\n", p->n_nodes,
          net->link_mode == CFG_LINKS_ASYNC ? "asynchronous (newest values, no waiting)" : "synchronous",
          net->link_messages != CFG_LINK_MESSAGES_NODE ? "one message per module and step"
          : net->link_batch > 1                         ? "one message per node and up to link_batch steps"
                                                        : "one message per node and step");
  uint64_t views[CFG_MAX_NODES]; /* each node's views from the view node */
  for (int k = 0; k < p->n_nodes; k++) {
    fprintf(out, "  node %s:", p->nodes[k]);
    for (int i = 0; i < net->n_modules; i++)
      if (p->module_node[i] == k) fprintf(out, " [module %s]", net->modules[i].name);
    if (p->phylogenetic_node == k) fprintf(out, " [phylogenetic]");
    for (int b = 0; b < net->n_behaviors; b++)
      if (p->behavior_node[b] == k) fprintf(out, " [behavior %s]", net->behaviors[b].name);
    if (placement_command_node(cfg) == k) fprintf(out, " (sends the commands)");
    /* what it receives: every other node's modules and the phylogenetic signal (see core_node.h) */
    size_t in = 0;
    int links = 0;
    for (int i = 0; i < net->n_modules; i++)
      if (p->module_node[i] != k) in += link_payload(net, i), links++;
    if (p->phylogenetic_node != k) in += 4, links++;
    views[k] = views_received(cfg, k);
    for (int f = 0; f < cfg->robot.n_filters; f++)
      if (views[k] >> f & 1u) in += 4 * cfg->robot.filters[f].len, links++;
    fprintf(out, "; receives %d link(s), %zu payload bytes a step\n", links, in);
  }
  for (int k = 0; k < p->n_nodes; k++)
    for (int f = 0; f < cfg->robot.n_filters; f++)
      if (views[k] >> f & 1u)
        fprintf(out, "  view %s: node %s -> node %s, %zu values (instead of filtering the frames there)\n",
                cfg->robot.filters[f].name, p->nodes[p->view_node], p->nodes[k], cfg->robot.filters[f].len);
  for (int i = 0; i < net->n_modules; i++) {
    const cfg_module *m = &net->modules[i];
    for (int j = 0; j < m->n_inputs; j++) {
      const cfg_input *in = &m->inputs[j];
      if (in->is_module && p->module_node[in->index] != p->module_node[i])
        fprintf(out, "  link %s -> %s%s: node %s -> node %s, %zu values\n", net->modules[in->index].name, m->name,
                in->feedback ? " (feedback)" : "", p->nodes[p->module_node[in->index]], p->nodes[p->module_node[i]],
                in->len);
    }
    for (int j = 0; j < m->n_signals; j++)
      if (p->module_node[m->signals[j]] != p->module_node[i])
        fprintf(out, "  signal %s -> %s%s: node %s -> node %s\n", net->modules[m->signals[j]].name, m->name,
                m->signal_feedback[j] ? " (feedback)" : "", p->nodes[p->module_node[m->signals[j]]],
                p->nodes[p->module_node[i]]);
  }
}
