# Benchmarks: `meson test -C build --benchmark --verbose`. Each prints its
# numbers next to a naive reference measured in the same run, never pass/fail
# on timing. Built against both scalar builds.
foreach variant : ['fixed', 'float']
  bench_kmeans_exe = executable('bench_kmeans_' + variant, 'bench_kmeans.c',
    dependencies : [idra_dep[variant], m_dep])
  benchmark('kmeans_' + variant, bench_kmeans_exe, timeout : 300)
endforeach
