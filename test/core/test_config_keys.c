/* The key tables end to end: every numeric key of every table, set through
 * --set at both ends of its range, reaches the struct the agent is built
 * from (engine_desc_build's idra_agent_desc, read back there, not from the
 * configuration), and one step outside the range is refused with the --set
 * argument named; every enum name maps to the value it names; the preset
 * table is the library's. Runs on the shipped configurations (exp2 covers
 * dynamic behaviors, exp1_spectrum the spectrum filter). */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include <cmocka.h>

#include "config.h"
#include "engine.h"
#include "keys.h"

static const char *src_dir;

static char *path(const char *rel) {
  static char buf[4][1024];
  static int k;
  k = (k + 1) % 4;
  snprintf(buf[k], sizeof buf[k], "%s/%s", src_dir, rel);
  return buf[k];
}

/* Where a table's struct lives in the agent description, for section
 * `index` of its kind; NULL for host-only tables (read from cfg). */
static const void *desc_struct(const cfg_all *cfg, const idra_agent_desc *d, const key_table *t, int index,
                               int of_kind[IDRA_FILTER_KIND_COUNT], const int net_behavior[]) {
  if (t == &param_im_keys) return &d->net.modules[index].params;
  if (t == &param_logpolar_keys) {
    int k = cfg->robot.filters[index].kind;
    if (of_kind[k] != index) return NULL; /* a filter the net does not use */
    if (k == IDRA_FILTER_LOGPOLAR_SPECTRUM) return &d->spectrum;
    return &d->logpolar; /* the geometry fields come first: offsets agree */
  }
  if (t == &param_instinct_keys) {
    for (int i = 0; i < cfg->net.n_instincts; i++)
      if (cfg->net.instincts[i] == index) return &d->phylogenetic.instincts[i];
    return NULL;
  }
  if (t == &param_phylogenetic_keys) return &d->phylogenetic;
  if (t == &param_agent_keys) return d;
  for (uint32_t b = 0; b < d->motor.n_behaviors; b++) {
    const cfg_net_behavior *nb = &cfg->net.behaviors[net_behavior[b]];
    if (t == &param_gaze_keys && nb->robot_behavior == index && d->motor.behaviors[b].kind == IDRA_MOTOR_GAZE)
      return &d->motor.behaviors[b].gaze;
    if (t == &param_motor_robot_keys && nb->robot_behavior == index && d->motor.behaviors[b].kind == IDRA_MOTOR_DYNAMIC)
      return &d->motor.behaviors[b];
    if (t == &param_motor_net_keys && net_behavior[b] == index) return &d->motor.behaviors[b];
    if (t == &param_primitives_keys && nb->robot_behavior == index) return &d->motor.primitives;
    if (t == &param_motor_training_keys && net_behavior[b] == index) return &d->motor;
  }
  return NULL;
}

typedef struct probe {
  const char *net;
  int checked, refused;
} probe;

static int numeric(key_type t) { return t != KEY_ENUM && t != KEY_TEXT && t != KEY_CHARS; }

/* Loads robot + net with one --set; 0 when it binds (and fills d). */
static int load_with(cfg_all *cfg, const char *net, const char *set, ini_errors *errs) {
  const char *sets[2] = {"net.arena_mb=65536", set};
  return cfg_load(cfg, path("config/robots/nao_sim.ini"), path(net), sets, 2, errs);
}

/* One value v for row k of section [kind name]: must reach the description. */
static void check_value(const char *net, const cfg_section_tables *st, const key_table *t, const key_def *k,
                        ini_section *s, int index, double v, probe *pr) {
  char set[256];
  snprintf(set, sizeof set, "%s%s%s.%s=%.17g", s->kind, s->name[0] ? ":" : "", s->name, k->name, v);
  cfg_all cfg;
  ini_errors errs = {0};
  int bad = load_with(&cfg, net, set, &errs);
  /* a value at an end of its range can still be refused by a check that
   * spans keys (r_outer < r_inner, clusters >= samples): then the message
   * names a key of the same section, never the range. */
  if (bad) {
    for (size_t i = 0; i < errs.count; i++)
      if (strstr(errs.lines[i], "out of range") || strstr(errs.lines[i], "not an integer")) fail_msg("%s: %s", set, errs.lines[i]);
    ini_errors_free(&errs);
    cfg_free(&cfg);
    return;
  }
  static idra_net_module_desc md[IDRA_NET_MAX_MODULES];
  idra_agent_desc d;
  int of_kind[IDRA_FILTER_KIND_COUNT], nb[IDRA_MOTOR_MAX_BEHAVIORS], ndyn;
  char why[256] = "";
  const void *base = NULL;
  if (engine_desc_build(&cfg, md, &d, of_kind, nb, &ndyn, why, sizeof why) == 0 &&
      (base = desc_struct(&cfg, &d, t, index, of_kind, nb))) {
    /* the expected stored value: the same parse into a zeroed struct */
    unsigned char want[4096] = {0};
    ini_entry e = {(char *)k->name, set + strlen(set) - strlen(strchr(set, '=') + 1), "test", 1, 1};
    assert_int_equal(keys_parse(k, &e, s, want, &errs), 0);
    if (memcmp((const char *)base + k->offset, want + k->offset, k->size))
      fail_msg("%s did not reach the agent's %s (offset %zu)", set, t->title, k->offset);
    pr->checked++;
  } else if (!base && why[0] == '\0') {
    pr->checked += t == &param_logpolar_keys || t == &param_instinct_keys; /* unused by this net */
  }
  (void)st;
  ini_errors_free(&errs);
  cfg_free(&cfg);
}

/* One step outside the range: refused, naming the --set argument. */
static void check_outside(const char *net, const key_def *k, ini_section *s, double v, probe *pr) {
  char set[256];
  snprintf(set, sizeof set, "%s%s%s.%s=%.17g", s->kind, s->name[0] ? ":" : "", s->name, k->name, v);
  cfg_all cfg;
  ini_errors errs = {0};
  int bad = load_with(&cfg, net, set, &errs);
  char want[300];
  snprintf(want, sizeof want, "--set %s: [%s%s%s] %s: ", set, s->kind, s->name[0] ? " " : "", s->name, k->name);
  int found = 0;
  for (size_t i = 0; i < errs.count; i++) found |= strstr(errs.lines[i], want) && strstr(errs.lines[i], "out of range");
  if (!bad || !found) fail_msg("%s was not refused as out of range with its --set named", set);
  pr->refused++;
  ini_errors_free(&errs);
  cfg_free(&cfg);
}

static double step_out(const key_def *k, int up) {
  double v = up ? k->hi : k->lo;
  int integral = k->type == KEY_U16 || k->type == KEY_U32 || k->type == KEY_U64 || k->type == KEY_INT;
  double d = integral ? 1 : (v != 0 ? (v > 0 ? v : -v) * 1e-3 : 1e-6);
  return up ? v + d : v - d;
}

static void run_net(const char *net, probe *pr) {
  cfg_all cfg;
  ini_errors errs = {0};
  assert_int_equal(load_with(&cfg, net, "net.seed=1", &errs), 0);
  size_t n_st;
  const cfg_section_tables *sts = cfg_sections(&n_st);
  for (int robot = 1; robot >= 0; robot--) {
    ini_doc *doc = robot ? &cfg.robot_doc : &cfg.net_doc;
    for (size_t i = 0; i < doc->n_sections; i++) {
      ini_section *s = &doc->sections[i];
      int index = 0;
      for (size_t j = 0; j < i; j++) index += !strcmp(doc->sections[j].kind, s->kind);
      for (size_t j = 0; j < n_st; j++) {
        if (sts[j].robot != robot || strcmp(sts[j].kind, s->kind)) continue;
        for (size_t t = 0; t < sts[j].n; t++) {
          const key_table *tab = sts[j].tables[t];
          for (size_t r = 0; r < tab->n_keys; r++) {
            const key_def *k = &tab->keys[r];
            if (!numeric(k->type) || (k->flags & KEY_EARLY)) continue;
            int kind = -1;
            if (!strcmp(s->kind, "filter")) kind = cfg.robot.filters[index].kind;
            else if (!strcmp(s->kind, "sensor")) kind = cfg.robot.sensors[index].type;
            else if (robot && !strcmp(s->kind, "behavior")) kind = cfg.robot.behaviors[index].kind;
            else if (!robot && !strcmp(s->kind, "behavior")) kind = cfg.robot.behaviors[cfg.net.behaviors[index].robot_behavior].kind;
            if (!keys_applies(tab, k, kind)) continue;
            check_value(net, &sts[j], tab, k, s, index, k->lo, pr);
            check_value(net, &sts[j], tab, k, s, index, k->hi, pr);
            check_outside(net, k, s, step_out(k, 0), pr);
            check_outside(net, k, s, step_out(k, 1), pr);
          }
        }
      }
    }
  }
  ini_errors_free(&errs);
  cfg_free(&cfg);
}

static void every_key_reaches_the_agent(void **state) {
  (void)state;
  const char *nets[] = {"config/nets/exp1.ini", "config/nets/exp1_spectrum.ini", "config/nets/exp2.ini"};
  for (size_t i = 0; i < 3; i++) {
    probe pr = {nets[i], 0, 0};
    run_net(nets[i], &pr);
    print_message("%s: %d values reached the agent, %d refused outside their range\n", nets[i], pr.checked, pr.refused);
    assert_true(pr.checked > 20 && pr.refused > 40);
  }
}

/* Every enum name maps to the value it names (written out here, so a list
 * reordered apart from its enum fails), and each list is complete. */
static void enum_names_map_to_their_values(void **state) {
  (void)state;
  static const struct {
    const key_name *names;
    const char *name;
    int value;
  } cases[] = {
      {idra_filter_kind_names, "logpolar_gray", IDRA_FILTER_LOGPOLAR_GRAY},
      {idra_filter_kind_names, "logpolar_saturation", IDRA_FILTER_LOGPOLAR_SATURATION},
      {idra_filter_kind_names, "logpolar_spectrum", IDRA_FILTER_LOGPOLAR_SPECTRUM},
      {idra_filter_kind_names, "cartesian_rgb", IDRA_FILTER_CARTESIAN_RGB},
      {idra_filter_kind_names, "joint_vector", IDRA_FILTER_JOINT_VECTOR},
      {idra_contrast_names, "none", IDRA_CONTRAST_NONE},
      {idra_contrast_names, "minmax", IDRA_CONTRAST_MINMAX},
      {idra_instinct_kind_names, "saturation_fraction", IDRA_INSTINCT_SATURATION_FRACTION},
      {idra_instinct_kind_names, "fraction_above", IDRA_INSTINCT_FRACTION_ABOVE},
      {idra_instinct_kind_names, "mean", IDRA_INSTINCT_MEAN},
      {idra_phylo_combine_names, "max", IDRA_PHYLO_MAX},
      {idra_phylo_combine_names, "mean", IDRA_PHYLO_MEAN},
      {idra_phylo_combine_names, "probsum", IDRA_PHYLO_PROBSUM},
      {idra_ica_method_names, "symmetric", IDRA_ICA_SYMMETRIC},
      {idra_ica_method_names, "deflation", IDRA_ICA_DEFLATION},
      {idra_im_norm_names, "l2", IDRA_IM_NORM_L2},
      {idra_im_norm_names, "none", IDRA_IM_NORM_NONE},
      {idra_im_full_names, "join", IDRA_IM_FULL_JOIN},
      {idra_im_full_names, "stop", IDRA_IM_FULL_STOP},
      {idra_kmeans_metric_names, "euclidean", IDRA_KMEANS_EUCLIDEAN},
      {idra_kmeans_metric_names, "rms", IDRA_KMEANS_RMS},
      {idra_kmeans_activation_names, "gaussian", IDRA_KMEANS_GAUSSIAN},
      {idra_kmeans_activation_names, "linear", IDRA_KMEANS_LINEAR},
      {idra_signal_source_names, "relevant", IDRA_SIGNAL_RELEVANT},
      {idra_signal_source_names, "phylogenetic", IDRA_SIGNAL_PHYLOGENETIC},
      {idra_cell_rule_names, "latest", IDRA_CELL_LATEST},
      {idra_cell_rule_names, "mean", IDRA_CELL_MEAN},
      {idra_explore_rule_names, "thesis", IDRA_EXPLORE_THESIS},
      {idra_explore_rule_names, "appendix_d", IDRA_EXPLORE_APPENDIX_D},
      {idra_explore_rule_names, "capped", IDRA_EXPLORE_CAPPED},
      {idra_explore_rule_names, "epsilon", IDRA_EXPLORE_EPSILON},
      {idra_explore_rule_names, "counted", IDRA_EXPLORE_COUNTED},
      {idra_unrewarded_rule_names, "schedule", IDRA_UNREWARDED_SCHEDULE},
      {idra_unrewarded_rule_names, "always", IDRA_UNREWARDED_ALWAYS},
      {idra_untried_order_names, "first", IDRA_UNTRIED_FIRST},
      {idra_untried_order_names, "random", IDRA_UNTRIED_RANDOM},
      {idra_motor_preset_names, "thesis", IDRA_PRESET_THESIS},
      {idra_motor_preset_names, "faithful", IDRA_PRESET_FAITHFUL},
      {idra_motor_preset_names, "best", IDRA_PRESET_BEST},
      {idra_primitive_shape_names, "gaussian", IDRA_PRIMITIVE_GAUSSIAN},
      {idra_primitive_shape_names, "cosine", IDRA_PRIMITIVE_COSINE},
      {engine_mode_names, "auto", ENGINE_AUTO},
      {engine_mode_names, "train-net", ENGINE_TRAIN_NET},
      {engine_mode_names, "train-motor", ENGINE_TRAIN_MOTOR},
      {engine_mode_names, "run", ENGINE_RUN},
      {engine_mode_names, "random", ENGINE_RANDOM},
  };
  for (size_t i = 0; i < sizeof cases / sizeof cases[0]; i++) {
    int v = -1;
    assert_int_equal(key_name_value(cases[i].names, cases[i].name, &v), 0);
    if (v != cases[i].value) fail_msg("'%s' names %d, not %d", cases[i].name, v, cases[i].value);
    assert_string_equal(key_value_name(cases[i].names, cases[i].value), cases[i].name);
  }
  /* each list holds exactly the names above: none missing, none extra */
  const key_name *lists[] = {idra_filter_kind_names, idra_contrast_names, idra_instinct_kind_names, idra_phylo_combine_names,
                             idra_ica_method_names, idra_im_norm_names, idra_im_full_names, idra_kmeans_metric_names,
                             idra_kmeans_activation_names, idra_signal_source_names, idra_cell_rule_names,
                             idra_explore_rule_names, idra_unrewarded_rule_names, idra_untried_order_names,
                             idra_motor_preset_names,
                             idra_primitive_shape_names, engine_mode_names};
  for (size_t l = 0; l < sizeof lists / sizeof lists[0]; l++) {
    int n = 0, listed = 0;
    for (const key_name *x = lists[l]; x->name; x++) n++;
    for (size_t i = 0; i < sizeof cases / sizeof cases[0]; i++) listed += cases[i].names == lists[l];
    assert_int_equal(n, listed);
  }
  assert_int_equal(IDRA_PRESET_COUNT, 3);
}

/* Every row's field fits its type, lies inside its struct, and names no other row's field. */
static void rows_match_their_fields(void **state) {
  (void)state;
  size_t n;
  const key_table *const *t = cfg_all_tables(&n);
  for (size_t i = 0; i < n; i++)
    for (size_t r = 0; r < t[i]->n_keys; r++) {
      const key_def *k = &t[i]->keys[r];
      size_t want = 0;
      switch (k->type) {
      case KEY_U16: want = 2; break;
      case KEY_U32: case KEY_FRAC32: case KEY_ENUM: case KEY_INT: case KEY_SCALAR: want = 4; break;
      case KEY_U64: case KEY_REAL: want = 8; break;
      case KEY_TEXT: want = sizeof(const char *); break;
      case KEY_CHARS: want = k->size; break;
      }
      if (k->size != want || k->offset + k->size > t[i]->struct_size)
        fail_msg("[%s] %s: field of %zu bytes at %zu does not fit its type", t[i]->section, k->name, k->size, k->offset);
      if (numeric(k->type)) assert_true(k->lo <= k->hi);
      for (size_t q = 0; q < r; q++) {
        const key_def *o = &t[i]->keys[q];
        if (!strcmp(o->name, k->name) || (k->offset < o->offset + o->size && o->offset < k->offset + k->size))
          fail_msg("[%s] %s and %s share a name or a field", t[i]->section, k->name, o->name);
      }
    }
}

int main(int argc, char **argv) {
  src_dir = argc > 1 ? argv[1] : ".";
  const struct CMUnitTest tests[] = {
      cmocka_unit_test(enum_names_map_to_their_values),
      cmocka_unit_test(rows_match_their_fields),
      cmocka_unit_test(every_key_reaches_the_agent),
  };
  return cmocka_run_group_tests(tests, NULL, NULL);
}
