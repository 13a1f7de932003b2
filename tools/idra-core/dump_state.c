#include "dump_state.h"

#include <math.h>
#include <string.h>

#include "idra/status.h"

/* Module and behavior names are INI identifiers; quotes and backslashes are
 * escaped anyway so that the output is always JSON. */
static void put_string(FILE *out, const char *s) {
  fputc('"', out);
  for (; *s; s++) {
    if (*s == '"' || *s == '\\') fputc('\\', out);
    if ((unsigned char)*s >= 0x20) fputc(*s, out);
  }
  fputc('"', out);
}

static double norm(const idra_s *v, uint32_t n) {
  double sum = 0;
  for (uint32_t j = 0; j < n; j++) sum += idra_to_double(v[j]) * idra_to_double(v[j]);
  return sqrt(sum);
}

static const char *phase_name(idra_im_phase p) {
  return p == IDRA_IM_TRAINED ? "trained" : p == IDRA_IM_READY ? "ready" : "collecting";
}

static void dump_module(const engine *e, uint32_t i, FILE *out) {
  const idra_im *im = &e->ag.net.modules[i];
  fprintf(out, "    {\"name\": ");
  put_string(out, e->mdesc[i].name);
  fprintf(out, ", \"layer\": %u, \"phase\": \"%s\", \"collected\": %u, \"train_samples\": %u, \"components\": %u,\n",
          e->mdesc[i].layer, phase_name(im->phase), im->collected, im->params.train_samples,
          im->phase == IDRA_IM_TRAINED ? im->ica.n_components : 0);
  fprintf(out, "     \"categories\": [");
  uint32_t n = im->phase == IDRA_IM_TRAINED ? im->kmeans.count : 0, dim = im->ica.n_components;
  for (uint32_t c = 0; c < n; c++)
    fprintf(out, "%s\n       {\"index\": %u, \"points\": %u, \"centroid_norm\": %.6g, \"weight\": %.6g, \"fixed\": %s}",
            c ? "," : "", c, im->kmeans.counts[c], norm(im->kmeans.centroids + (size_t)c * dim, dim),
            idra_to_double(im->ontogenetic.weights[c]), idra_ontogenetic_is_fixed(&im->ontogenetic, c) ? "true" : "false");
  fprintf(out, "%s]}", n ? "\n     " : "");
}

static void dump_behavior(const engine *e, uint32_t b, FILE *out) {
  const idra_motor_slot *s = &e->ag.motor.slots[b];
  const idra_behavior *t = &s->table;
  const uint32_t cols = t->params.max_movements;
  fprintf(out, "    {\"name\": ");
  put_string(out, e->cfg->net.behaviors[e->net_behavior[b]].name);
  fprintf(out, ", \"motor_clusters\": %u, \"collected\": %u, \"states_seen\": %u, \"movements\": %u,\n", s->clusters.count,
          s->collected, t->n_states_seen, t->n_movements);
  fprintf(out, "     \"picks\": {\"best\": %u, \"untried\": %u, \"new\": %u},\n     \"table\": [", t->picks[IDRA_PICK_BEST],
          t->picks[IDRA_PICK_UNTRIED], t->picks[IDRA_PICK_NEW]);
  int first_row = 1;
  for (uint32_t r = 0; r < t->params.max_states; r++) {
    if (!t->state_seen[r]) continue;
    fprintf(out, "%s\n       {\"state\": %u, \"cells\": [", first_row ? "" : ",", r);
    first_row = 0;
    int first = 1;
    for (uint32_t m = 0; m < t->n_movements; m++) {
      uint32_t v = t->cell_visits[(size_t)r * cols + m];
      if (!v) continue;
      fprintf(out, "%s{\"movement\": %u, \"value\": %.6g, \"visits\": %u}", first ? "" : ", ", m,
              idra_to_double(t->cell_value[(size_t)r * cols + m]), v);
      first = 0;
    }
    fprintf(out, "]}");
  }
  fprintf(out, "%s]}", first_row ? "" : "\n     ");
}

int dump_state_json(const engine *e, const char *path, FILE *out) {
  engine_mode m = engine_mode_get(e); /* an agent without dynamic behaviors runs once its net is trained */
  fprintf(out, "{\"state\": ");
  put_string(out, path);
  fprintf(out, ",\n  \"config_hash\": \"%016llx\", \"scalar\": \"%s\", \"mode\": \"%s\", \"steps\": %llu,\n  \"modules\": [\n",
          (unsigned long long)e->cfg->hash, IDRA_SCALAR_FIXED ? "fixed" : "float",
          m == ENGINE_TRAIN_NET ? "train-net" : m == ENGINE_TRAIN_MOTOR ? "train-motor" : "run",
          (unsigned long long)e->ag.steps);
  for (uint32_t i = 0; i < e->ag.net.n_modules; i++) {
    dump_module(e, i, out);
    fputs(i + 1 < e->ag.net.n_modules ? ",\n" : "\n", out);
  }
  fprintf(out, "  ],\n  \"behaviors\": [");
  int first = 1;
  for (uint32_t b = 0; b < e->ag.motor.params.n_behaviors; b++) {
    if (e->ag.motor.params.behaviors[b].kind != IDRA_MOTOR_DYNAMIC) continue;
    fputs(first ? "\n" : ",\n", out);
    dump_behavior(e, b, out);
    first = 0;
  }
  fprintf(out, "%s]\n}\n", first ? "" : "\n  ");
  return ferror(out) ? -1 : 0;
}
