# Benchmarks arrive with the algorithms (issue 3).

if get_option('tools') and get_option('sim')
  bench_sim = executable('bench_sim', 'bench_sim.c', dependencies : sim_core_dep)
  benchmark('sim_lockstep', bench_sim, args : [meson.project_source_root() / 'config' / 'scenes' / 'exp2.ini'],
    timeout : 300)
endif
