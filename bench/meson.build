# Benchmarks arrive with the algorithms (issue 3).

# Filters, instinct and gaze step: per-call times in both scalar builds.
foreach variant : ['fixed', 'float']
  benchmark('filters_' + variant, executable('bench_filters_' + variant, 'bench_filters.c',
    dependencies : idra_dep[variant]), timeout : 300)
endforeach
