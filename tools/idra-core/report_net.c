#include "report_net.h"

#include <stdlib.h>
#include <string.h>

#include "keys.h"
#include "placement.h"

static const char *const STATE_NAMES[] = {"network", "module", "joints"};

static const char *signal_name(int v) { return key_value_name(idra_signal_source_names, v); }
/* A parameter as the decimal it was written as (the shortest that gives the stored value), for %g. */
static double sd(idra_s v) {
  char b[40];
  keys_format_scalar(v, b, sizeof b);
  return strtod(b, NULL);
}
static double frac(uint32_t v) {
  char b[40];
  keys_format_frac32(v, b, sizeof b);
  return strtod(b, NULL);
}

static double mb(size_t b) { return (double)b / 1048576.0; }

static void input_name(const cfg_all *cfg, const cfg_input *in, char *buf, size_t n) {
  if (in->is_module) snprintf(buf, n, "%s%s", cfg->net.modules[in->index].name, in->feedback ? " (feedback)" : "");
  else snprintf(buf, n, "%s", cfg->robot.filters[in->index].name);
}

/* The kind of section i of this kind (the bit its tables' rows test), -1 for kinds without. */
static int section_kind(const cfg_all *cfg, const char *kind, int robot, int i) {
  if (robot && !strcmp(kind, "sensor")) return cfg->robot.sensors[i].type;
  if (robot && !strcmp(kind, "filter")) return cfg->robot.filters[i].kind;
  if (robot && !strcmp(kind, "behavior")) return cfg->robot.behaviors[i].kind;
  if (!robot && !strcmp(kind, "behavior")) return cfg->robot.behaviors[cfg->net.behaviors[i].robot_behavior].kind;
  return -1;
}

/* Every key of every section of doc with its value and where it came from:
 * the file's line, a --set, the preset, or the library's default. */
static void print_keys(cfg_all *cfg, ini_doc *doc, int robot, FILE *out) {
  size_t n_st;
  const cfg_section_tables *sts = cfg_sections(&n_st);
  for (size_t i = 0; i < doc->n_sections; i++) {
    ini_section *s = &doc->sections[i];
    const cfg_section_tables *st = NULL;
    for (size_t j = 0; j < n_st; j++)
      if (sts[j].robot == robot && !strcmp(sts[j].kind, s->kind)) st = &sts[j];
    if (!st) continue;
    int index = 0;
    for (size_t j = 0; j < i; j++) index += !strcmp(doc->sections[j].kind, s->kind);
    int kind = section_kind(cfg, s->kind, robot, index);
    const char *preset = NULL;
    if (!robot && !strcmp(s->kind, "behavior") && kind == PARAM_BEHAVIOR_DYNAMIC)
      preset = key_value_name(idra_motor_preset_names, cfg->net.behaviors[index].preset);
    for (size_t t = 0; t < st->n; t++) {
      const key_table *tab = st->tables[t];
      const void *base = cfg_table_base(cfg, tab, index);
      for (size_t k = 0; k < tab->n_keys; k++) {
        const key_def *row = &tab->keys[k];
        if (!keys_applies(tab, row, kind)) continue;
        const ini_entry *e = keys_find(row, s);
        char value[160], from[200];
        keys_format(row, base, value, sizeof value);
        if (e && e->line > 0) snprintf(from, sizeof from, "%s:%d", e->file, e->line);
        else if (e) snprintf(from, sizeof from, "%s", e->file);
        else if (preset && cfg_key_from_preset(tab, row)) snprintf(from, sizeof from, "preset %s", preset);
        else if (tab == &param_agent_keys && cfg->net.hebbian_from)
          snprintf(from, sizeof from, "preset %s", cfg->net.hebbian_from);
        else if (row->type == KEY_TEXT && !value[0]) continue;
        else snprintf(from, sizeof from, "default");
        fprintf(out, "  [%s%s%s] %s = %s  (%s)\n", s->kind, s->name[0] ? " " : "", s->name, row->name, value, from);
      }
    }
  }
}

int report_net_check(const cfg_all *cfg, const engine_sizes *sz, FILE *out, FILE *err) {
  const cfg_robot *r = &cfg->robot;
  const cfg_net *net = &cfg->net;
  fprintf(out, "robot %s (%s): %d sensors, %d filters, %d instincts, %d actuators, %d behaviors\n", r->name, r->file,
          r->n_sensors, r->n_filters, r->n_instincts, r->n_actuators, r->n_behaviors);
  fprintf(out, "net %s (%s): %d modules in %d layer(s), output %s, seed %llu, config hash %016llx\n", net->name,
          net->file, net->n_modules, net->n_layers, net->output >= 0 ? net->modules[net->output].name : "-",
          (unsigned long long)net->seed, (unsigned long long)cfg->hash);
  fprintf(out, "phylogenetic (%s):", key_value_name(idra_phylo_combine_names, net->phylogenetic.combine));
  for (int i = 0; i < net->n_instincts; i++) {
    const cfg_instinct *in = &r->instincts[net->instincts[i]];
    fprintf(out, " %s(%s, threshold %g, gain %g)", in->name, r->filters[in->filter].name, sd(in->p.threshold),
            sd(in->p.gain));
  }
  fprintf(out, "%s\n", net->n_instincts ? "" : " none (the signal is always 0)");
  for (int layer = 1; layer <= net->n_layers; layer++) {
    fprintf(out, "layer %d\n", layer);
    for (int i = 0; i < net->n_modules; i++) {
      const cfg_module *m = &net->modules[i];
      if (m->layer != layer) continue;
      fprintf(out, "  module %s: input", m->name);
      for (int j = 0; j < m->n_inputs; j++) {
        char nm[80];
        input_name(cfg, &m->inputs[j], nm, sizeof nm);
        fprintf(out, "%s %s [%zu]", j ? " +" : "", nm, m->inputs[j].len);
      }
      fprintf(out, " = %zu values\n", m->dim);
      if (m->n_signals) {
        fprintf(out, "    signal links from:");
        for (int j = 0; j < m->n_signals; j++)
          fprintf(out, " %s%s", net->modules[m->signals[j]].name, m->signal_feedback[j] ? " (feedback)" : "");
        fputc('\n', out);
      }
      const idra_im_params *p = &m->p;
      unsigned kept = p->ica.max_components < m->dim ? p->ica.max_components : (unsigned)m->dim;
      fprintf(out, "    ICA: %u samples, at most %u components (%u usable from %zu inputs), %u iterations, tol %g, eig %g, %s\n",
              p->train_samples, p->ica.max_components, kept, m->dim, p->ica.max_iter, frac(p->ica.tol),
              frac(p->ica.eig_threshold), key_value_name(idra_ica_method_names, p->ica.method));
      fprintf(out, "    categories: at most %u, %s projections, %s join %g, %s width %g, gate %g, min distance %g, max points %u\n",
              p->kmeans.max_clusters, p->normalise == IDRA_IM_NORM_L2 ? "L2-normalised" : "raw",
              p->kmeans.metric == IDRA_KMEANS_RMS ? "RMS" : "Euclidean", sd(p->kmeans.threshold),
              p->kmeans.activation == IDRA_KMEANS_LINEAR ? "linear" : "Gaussian", sd(p->kmeans.width), sd(p->creation_gate),
              sd(p->kmeans.min_centroid_distance), p->kmeans.max_points);
      fprintf(out, "    Hebbian: eta %g, fix at %g, h = %s; output %u values\n", sd(p->ontogenetic.learning_rate),
              sd(p->ontogenetic.fix_threshold), signal_name(net->agent.hebbian), p->kmeans.max_clusters);
    }
  }
  for (int i = 0; i < net->n_behaviors; i++) {
    const cfg_net_behavior *b = &net->behaviors[i];
    const cfg_robot_behavior *rb = &r->behaviors[b->robot_behavior];
    fprintf(out, "behavior %s (%s):", b->name, key_value_name(param_behavior_kind_names, rb->kind));
    for (int k = 0; k < rb->n_actuators; k++) fprintf(out, " %s", r->actuators[rb->actuators[k]].name);
    fprintf(out, " on %s%s\n", r->prefix, rb->channel);
    if (rb->kind == PARAM_BEHAVIOR_GAZE) {
      const idra_gaze_params *g = &b->gaze;
      fprintf(out, "  driven by %s's relevant signal; c1 %g c2 %g c3 %g; box yaw [%g, %g] pitch [%g, %g] rad; ",
              net->modules[b->signal_module].name, sd(g->c1), sd(g->c2), sd(g->c3), sd(g->yaw_min), sd(g->yaw_max),
              sd(g->pitch_min), sd(g->pitch_max));
      if (g->return_gain > 0)
        fprintf(out, "returns to its learned goal, gain %g, after %u silent steps\n", sd(g->return_gain),
                g->return_after);
      else
        fputs("the thesis walk\n", out);
    } else {
      const idra_motor_behavior_params *mb = &b->motor;
      const idra_behavior_params *pol = &mb->policy;
      int st = mb->state_source == IDRA_STATE_MODULE ? 1 : mb->state_source == IDRA_STATE_JOINTS ? 2 : 0;
      fprintf(out, "  preset %s: state %s%s%s (%zu values) in %u clusters from %u samples, reward %s, Hebbian %s,\n",
              key_value_name(idra_motor_preset_names, b->preset), STATE_NAMES[st], st == 1 ? " " : "",
              st == 1 ? net->modules[b->state_module].name : "", b->state_dim, mb->n_clusters, b->training.train_samples,
              signal_name(mb->reward), signal_name(net->agent.hebbian));
      fprintf(out,
              "  cells %s, explore %s (%s untried), select > %g, K %u / %g, epsilon %g, bonus %g, growth %g, "
              "discount %g, %u movements at most;\n",
              key_value_name(idra_cell_rule_names, pol->cell_rule), key_value_name(idra_explore_rule_names, pol->explore),
              key_value_name(idra_untried_order_names, pol->untried_order), sd(pol->select_threshold), pol->capped_k,
              sd(pol->capped_threshold), sd(pol->epsilon), sd(pol->bonus), sd(pol->growth), sd(pol->discount),
              pol->max_movements);
      fprintf(out, "  %u primitives sigma %g, %u samples over %g s, stroke %g rad\n", rb->primitives.count,
              sd(rb->primitives.sigma), rb->primitives.samples, sd(rb->motor.duration), sd(rb->motor.policy.stroke));
    }
  }
  placement_report(cfg, out);
  fprintf(out, "keys (value, where it came from):\n");
  print_keys((cfg_all *)cfg, (ini_doc *)&cfg->robot_doc, 1, out);
  print_keys((cfg_all *)cfg, (ini_doc *)&cfg->net_doc, 0, out);
  for (size_t i = 0; i < cfg->notes.count; i++) fprintf(out, "note: %s\n", cfg->notes.lines[i]);
  fprintf(out, "memory: filters %.2f MB, network %.2f MB running / %.2f MB training, training workspace %.2f MB; "
               "largest arena %.2f MB of %g MB allowed\n",
          mb(sz->filters), mb(sz->net_run), mb(sz->net_train), mb(sz->workspace), mb(sz->total), net->arena_mb);
  if (mb(sz->total) > net->arena_mb) {
    /* the line that set it, else the [net] header's (the default was too small) */
    const ini_section *ns = ini_doc_find((ini_doc *)&cfg->net_doc, "net", "");
    const ini_entry *e = ini_doc_entry(&cfg->net_doc, "net", "", "arena_mb");
    const char *file = e ? e->file : net->file;
    int line = e ? e->line : ns ? ns->line : 0;
    fflush(out); /* the report first, then the reason, when both go to one terminal */
    fprintf(err, "%s:%d: [net] arena_mb: the agent needs %.2f MB while training, more than %g MB\n", file, line,
            mb(sz->total), net->arena_mb);
    return 2;
  }
  fprintf(out, "bind: ok\n");
  return 0;
}

/* A DOT tooltip listing every key of table t (for sections of this kind) with its value in base. */
static void dot_tooltip(FILE *out, const key_table *t, const void *base, int kind) {
  fputs(", tooltip=\"", out);
  for (size_t k = 0, first = 1; k < t->n_keys; k++) {
    if (!keys_applies(t, &t->keys[k], kind) || t->keys[k].type == KEY_TEXT) continue;
    char v[128];
    keys_format(&t->keys[k], base, v, sizeof v);
    fprintf(out, "%s%s = %s", first ? "" : "\\n", t->keys[k].name, v);
    first = 0;
  }
  fputc('"', out);
}

int report_net_dot(const cfg_all *cfg, FILE *out) {
  const cfg_robot *r = &cfg->robot;
  const cfg_net *net = &cfg->net;
  fprintf(out, "digraph \"%s\" {\n  rankdir=LR;\n  node [fontname=\"Helvetica\"];\n", net->name);
  int used[CFG_MAX_FILTERS] = {0};
  for (int i = 0; i < net->n_instincts; i++) used[r->instincts[net->instincts[i]].filter] = 1;
  for (int m = 0; m < net->n_modules; m++)
    for (int j = 0; j < net->modules[m].n_inputs; j++)
      if (!net->modules[m].inputs[j].is_module) used[net->modules[m].inputs[j].index] = 1;
  for (int i = 0; i < r->n_filters; i++)
    if (used[i])
      fprintf(out, "  \"f_%s\" [shape=box, label=\"%s\\n%s [%zu]\"];\n", r->filters[i].name, r->filters[i].name,
              cfg_filter_kind_name(r->filters[i].kind), r->filters[i].len);
  fprintf(out, "  phylo [shape=diamond, color=red, label=\"phylogenetic\"];\n");
  for (int i = 0; i < net->n_instincts; i++) {
    const cfg_instinct *in = &r->instincts[net->instincts[i]];
    fprintf(out, "  \"f_%s\" -> phylo [color=red, label=\"%s\"];\n", r->filters[in->filter].name, in->name);
  }
  /* Clusters: one per node of a placed net (layers in the labels), else one per layer. */
  const cfg_placement *pl = &net->placement;
  const int placed = pl->n_nodes > 0, n_clusters = placed ? pl->n_nodes : net->n_layers;
  for (int c = 0; c < n_clusters; c++) {
    if (placed) fprintf(out, "  subgraph \"cluster_node_%s\" {\n    label=\"node %s\";\n", pl->nodes[c], pl->nodes[c]);
    else fprintf(out, "  subgraph cluster_layer%d {\n    label=\"layer %d\";\n", c + 1, c + 1);
    if (placed && pl->phylogenetic_node == c) fprintf(out, "    phylo;\n");
    for (int i = 0; placed && pl->view_node == c && i < r->n_filters; i++) /* [net] view_node: the camera's views */
      if (used[i] && placement_camera_view(r->filters[i].kind)) fprintf(out, "    \"f_%s\";\n", r->filters[i].name);
    for (int b = 0; placed && b < net->n_behaviors; b++)
      if (pl->behavior_node[b] == c) fprintf(out, "    \"b_%s\";\n", net->behaviors[b].name);
    for (int m = 0; m < net->n_modules; m++)
      if (placed ? pl->module_node[m] == c : net->modules[m].layer == c + 1) {
        if (placed)
          fprintf(out, "    \"m_%s\" [shape=ellipse, label=\"%s\\nlayer %d, %zu -> %u\"%s", net->modules[m].name,
                  net->modules[m].name, net->modules[m].layer, net->modules[m].dim, net->modules[m].p.kmeans.max_clusters,
                  m == net->output ? ", peripheries=2" : "");
        else
        fprintf(out, "    \"m_%s\" [shape=ellipse, label=\"%s\\n%zu -> %u\"%s", net->modules[m].name,
                net->modules[m].name, net->modules[m].dim, net->modules[m].p.kmeans.max_clusters,
                m == net->output ? ", peripheries=2" : "");
        dot_tooltip(out, &param_im_keys, &net->modules[m].p, -1); /* the module's keys, from its table */
        fputs("];\n", out);
      }
    fprintf(out, "  }\n");
  }
  for (int m = 0; m < net->n_modules; m++) {
    const cfg_module *x = &net->modules[m];
    fprintf(out, "  phylo -> \"m_%s\" [color=red, style=dotted];\n", x->name);
    for (int j = 0; j < x->n_inputs; j++) {
      const cfg_input *in = &x->inputs[j];
      if (in->is_module)
        fprintf(out, "  \"m_%s\" -> \"m_%s\" [label=\"%zu\"%s];\n", net->modules[in->index].name, x->name, in->len,
                in->feedback ? ", style=dashed, constraint=false" : "");
      else
        fprintf(out, "  \"f_%s\" -> \"m_%s\" [label=\"%zu\"];\n", r->filters[in->index].name, x->name, in->len);
    }
    for (int j = 0; j < x->n_signals; j++)
      fprintf(out, "  \"m_%s\" -> \"m_%s\" [color=blue, label=\"signal\"%s];\n", net->modules[x->signals[j]].name,
              x->name, x->signal_feedback[j] ? ", style=dashed, constraint=false" : "");
  }
  for (int i = 0; i < net->n_behaviors; i++) {
    const cfg_net_behavior *b = &net->behaviors[i];
    const cfg_robot_behavior *rb = &r->behaviors[b->robot_behavior];
    fprintf(out, "  \"b_%s\" [shape=hexagon, label=\"%s\\n%s\"", b->name, b->name,
            rb->kind == PARAM_BEHAVIOR_GAZE ? "gaze" : key_value_name(idra_motor_preset_names, b->preset));
    if (rb->kind == PARAM_BEHAVIOR_GAZE) dot_tooltip(out, &param_gaze_keys, &b->gaze, rb->kind);
    else dot_tooltip(out, &param_motor_net_keys, &b->motor, rb->kind);
    fputs("];\n", out);
    fprintf(out, "  \"m_%s\" -> \"b_%s\" [color=blue, label=\"relevant\"];\n", net->modules[b->signal_module].name, b->name);
    if (rb->kind == PARAM_BEHAVIOR_DYNAMIC && b->motor.state_source != IDRA_STATE_JOINTS)
      fprintf(out, "  \"m_%s\" -> \"b_%s\" [label=\"state\"];\n",
              net->modules[b->motor.state_source == IDRA_STATE_MODULE ? b->state_module : net->output].name, b->name);
  }
  fprintf(out, "}\n");
  return 0;
}
