#include "report_net.h"

static const char *const SIGNAL_NAMES[] = {"relevant", "phylogenetic"};
static const char *const PRESET_NAMES[] = {"thesis", "faithful", "best"};
static const char *const STATE_NAMES[] = {"network", "module", "joints"};
static const char *const EXPLORE_NAMES[] = {"thesis", "appendix_d", "capped", "epsilon"};

static double mb(size_t b) { return (double)b / 1048576.0; }

static void input_name(const cfg_all *cfg, const cfg_input *in, char *buf, size_t n) {
  if (in->is_module) snprintf(buf, n, "%s%s", cfg->net.modules[in->index].name, in->feedback ? " (feedback)" : "");
  else snprintf(buf, n, "%s", cfg->robot.filters[in->index].name);
}

int report_net_check(const cfg_all *cfg, const engine_sizes *sz, FILE *out, FILE *err) {
  const cfg_robot *r = &cfg->robot;
  const cfg_net *net = &cfg->net;
  fprintf(out, "robot %s (%s): %d sensors, %d filters, %d instincts, %d actuators, %d behaviors\n", r->name, r->file,
          r->n_sensors, r->n_filters, r->n_instincts, r->n_actuators, r->n_behaviors);
  fprintf(out, "net %s (%s): %d modules in %d layer(s), output %s, seed %llu, config hash %016llx\n", net->name,
          net->file, net->n_modules, net->n_layers, net->output >= 0 ? net->modules[net->output].name : "-",
          (unsigned long long)net->seed, (unsigned long long)cfg->hash);
  fprintf(out, "phylogenetic (%s):", net->combine == 0 ? "max" : net->combine == 1 ? "mean" : "probsum");
  for (int i = 0; i < net->n_instincts; i++) {
    const cfg_instinct *in = &r->instincts[net->instincts[i]];
    fprintf(out, " %s(%s, threshold %g, gain %g)", in->name, r->filters[in->filter].name, in->threshold, in->gain);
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
      unsigned kept = m->ica_components < m->dim ? m->ica_components : (unsigned)m->dim;
      fprintf(out, "    ICA: %u samples, at most %u components (%u usable from %zu inputs), %u iterations, tol %g, eig %g, %s\n",
              m->ica_samples, m->ica_components, kept, m->dim, m->ica_max_iter, m->ica_tol, m->ica_eig_threshold,
              m->ica_deflation ? "deflation" : "symmetric");
      fprintf(out, "    categories: at most %u, %s projections, %s join %g, %s width %g, gate %g, min distance %g, max points %u\n",
              m->max_categories, m->normalise_l2 ? "L2-normalised" : "raw", m->metric_rms ? "RMS" : "Euclidean",
              m->join_threshold, m->activation_linear ? "linear" : "Gaussian", m->width, m->gate,
              m->min_centroid_distance, m->max_points);
      fprintf(out, "    Hebbian: eta %g, fix at %g, h = %s; output %u values\n", m->learning_rate, m->fix_threshold,
              SIGNAL_NAMES[m->hebbian], m->max_categories);
    }
  }
  for (int i = 0; i < net->n_behaviors; i++) {
    const cfg_net_behavior *b = &net->behaviors[i];
    const cfg_robot_behavior *rb = &r->behaviors[b->robot_behavior];
    fprintf(out, "behavior %s (%s):", b->name, rb->kind == CFG_BEHAVIOR_GAZE ? "gaze" : "dynamic");
    for (int k = 0; k < rb->n_actuators; k++) fprintf(out, " %s", r->actuators[rb->actuators[k]].name);
    fprintf(out, " on %s%s\n", r->prefix, rb->channel);
    if (rb->kind == CFG_BEHAVIOR_GAZE) {
      fprintf(out, "  driven by %s's relevant signal; c1 %g c2 %g c3 %g; box yaw [%g, %g] pitch [%g, %g] rad\n",
              net->modules[b->signal_module].name, rb->c1, rb->c2, rb->c3, rb->yaw_min, rb->yaw_max, rb->pitch_min,
              rb->pitch_max);
    } else {
      fprintf(out, "  preset %s: state %s%s%s (%zu values) in %u clusters from %u samples, reward %s, Hebbian %s,\n",
              PRESET_NAMES[b->preset], STATE_NAMES[b->state], b->state == CFG_STATE_MODULE ? " " : "",
              b->state == CFG_STATE_MODULE ? net->modules[b->state_module].name : "", b->state_dim, b->clusters,
              b->motor_samples, SIGNAL_NAMES[b->reward], SIGNAL_NAMES[b->hebbian]);
      fprintf(out, "  cells %s, explore %s (%s untried), select > %g, K %u / %g, epsilon %g, %u movements at most;\n",
              b->cell_mean ? "mean" : "latest", EXPLORE_NAMES[b->explore], b->untried_random ? "random" : "first",
              b->select_threshold, b->capped_k, b->capped_threshold, b->epsilon, b->max_movements);
      fprintf(out, "  %d primitives sigma %g, %d samples over %g s, stroke %g rad\n", rb->primitives, rb->sigma,
              rb->samples, rb->duration, rb->stroke);
    }
  }
  fprintf(out, "memory: filters %.2f MB, network %.2f MB running / %.2f MB training, training workspace %.2f MB; "
               "largest arena %.2f MB of %g MB allowed\n",
          mb(sz->filters), mb(sz->net_run), mb(sz->net_train), mb(sz->workspace), mb(sz->total), net->arena_mb);
  if (mb(sz->total) > net->arena_mb) {
    fprintf(err, "%s: [net] arena_mb: the agent needs %.2f MB while training, more than %g MB\n", net->file,
            mb(sz->total), net->arena_mb);
    return 2;
  }
  fprintf(out, "bind: ok\n");
  return 0;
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
  for (int layer = 1; layer <= net->n_layers; layer++) {
    fprintf(out, "  subgraph cluster_layer%d {\n    label=\"layer %d\";\n", layer, layer);
    for (int m = 0; m < net->n_modules; m++)
      if (net->modules[m].layer == layer)
        fprintf(out, "    \"m_%s\" [shape=ellipse, label=\"%s\\n%zu -> %u\"%s];\n", net->modules[m].name,
                net->modules[m].name, net->modules[m].dim, net->modules[m].max_categories,
                m == net->output ? ", peripheries=2" : "");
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
    fprintf(out, "  \"b_%s\" [shape=hexagon, label=\"%s\\n%s\"];\n", b->name, b->name,
            rb->kind == CFG_BEHAVIOR_GAZE ? "gaze" : PRESET_NAMES[b->preset]);
    fprintf(out, "  \"m_%s\" -> \"b_%s\" [color=blue, label=\"relevant\"];\n", net->modules[b->signal_module].name, b->name);
    if (rb->kind == CFG_BEHAVIOR_DYNAMIC && b->state != CFG_STATE_JOINTS)
      fprintf(out, "  \"m_%s\" -> \"b_%s\" [label=\"state\"];\n",
              net->modules[b->state == CFG_STATE_MODULE ? b->state_module : net->output].name, b->name);
  }
  fprintf(out, "}\n");
  return 0;
}
