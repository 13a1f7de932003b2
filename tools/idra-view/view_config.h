/* What idra-view takes from the robot and net files: the channel prefix and
 * the filter its first module reads (so the filter panel shows that map,
 * with that geometry). */
#ifndef IDRA_VIEW_CONFIG_H
#define IDRA_VIEW_CONFIG_H
#include <stddef.h>

#include "view_filter.h"

#ifdef __cplusplus
extern "C" {
#endif

/* 0, or 2 with the configuration's problems printed (file:line). A first
 * module that reads no log-polar filter leaves spec->kind -1. */
int view_config_load(const char *robot, const char *net, const char *const *sets, int n_sets, view_filter_spec *spec,
                     char *prefix, size_t prefix_size);

#ifdef __cplusplus
}
#endif
#endif
