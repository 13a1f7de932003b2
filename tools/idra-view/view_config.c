#include "view_config.h"

#include <stdio.h>

#include "config.h"

int view_config_load(const char *robot, const char *net, const char *const *sets, int n_sets, view_filter_spec *spec,
                     char *prefix, size_t prefix_size) {
  static cfg_all cfg;
  ini_errors errs = {0};
  if (cfg_load(&cfg, robot, net, sets, n_sets, &errs)) {
    ini_errors_print(&errs, stderr);
    ini_errors_free(&errs);
    cfg_free(&cfg);
    return 2;
  }
  ini_errors_free(&errs);
  snprintf(prefix, prefix_size, "%s", cfg.robot.prefix);
  spec->kind = -1, spec->defaults = 0;
  const cfg_module *m = &cfg.net.modules[0];
  for (int j = 0; j < m->n_inputs; j++) {
    if (m->inputs[j].is_module) continue;
    const cfg_filter *f = &cfg.robot.filters[m->inputs[j].index];
    if (f->kind == IDRA_FILTER_LOGPOLAR_GRAY || f->kind == IDRA_FILTER_LOGPOLAR_SATURATION ||
        f->kind == IDRA_FILTER_LOGPOLAR_SPECTRUM) {
      spec->kind = f->kind, spec->params = f->lp;
      break;
    }
  }
  cfg_free(&cfg);
  return 0;
}
