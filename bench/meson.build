# Benchmarks (meson test --benchmark), never part of the tests. Configure a
# separate build with -Dnative=true -Dbuildtype=release to measure.

bench_ica_exe = {}
foreach variant : ['fixed', 'float']
  bench_ica_exe += {variant : executable('bench_ica_' + variant, 'bench_ica.c', '../tools/common/ica_eval.c',
    include_directories : include_directories('../tools/common'),
    dependencies : [idra_dep[variant], m_dep])}
endforeach

# FastICA against scikit-learn (makes build/.venv-bench with numpy and scikit-learn on first use).
bench_python = find_program('python3')
benchmark('ica_vs_sklearn', bench_python,
  args : [files('ica_vs_sklearn.py'), '--venv', meson.project_build_root() / '.venv-bench',
          '--fixed', bench_ica_exe['fixed'], '--float', bench_ica_exe['float'],
          '--work', meson.current_build_dir()],
  timeout : 1800, verbose : true)

if get_option('tools') and get_option('sim')
  bench_sim = executable('bench_sim', 'bench_sim.c', dependencies : sim_core_dep)
  benchmark('sim_lockstep', bench_sim, args : [meson.project_source_root() / 'config' / 'scenes' / 'exp2.ini'],
    timeout : 300)
endif
# Benchmarks: `meson test -C build --benchmark --verbose`. Each prints its
# numbers next to a naive reference measured in the same run, never pass/fail
# on timing. Built against both scalar builds.
foreach variant : ['fixed', 'float']
  bench_kmeans_exe = executable('bench_kmeans_' + variant, 'bench_kmeans.c',
    dependencies : [idra_dep[variant], m_dep])
  benchmark('kmeans_' + variant, bench_kmeans_exe, timeout : 300)
endforeach

# Filters, instinct and gaze step: per-call times in both scalar builds.
foreach variant : ['fixed', 'float']
  benchmark('filters_' + variant, executable('bench_filters_' + variant, 'bench_filters.c',
    dependencies : idra_dep[variant]), timeout : 300)
endforeach

# The Intentional Architecture: filters + idra_net_step of the experiment-1
# and -2 networks, arena sizes, and projection + activations against numpy.
bench_net_exe = {}
foreach variant : ['fixed', 'float']
  bench_net_exe += {variant : executable('bench_net_' + variant, 'bench_net.c', dependencies : idra_dep[variant])}
  benchmark('net_' + variant, bench_net_exe[variant], timeout : 600)
endforeach
benchmark('net_vs_numpy', find_program('python3'),
  args : [files('net_vs_numpy.py'), '--venv', meson.project_build_root() / '.venv-bench',
          '--fixed', bench_net_exe['fixed'], '--float', bench_net_exe['float']],
  timeout : 1800, verbose : true)
# One idra_agent_step of the experiment-2 agent on the toy arm world, and the agent's memory.
foreach variant : ['fixed', 'float']
  benchmark('agent_' + variant, executable('bench_agent_' + variant, 'bench_agent.c',
    '../test/toyworld_exp2.c', '../test/exp2_agent.c', include_directories : include_directories('../test'),
    dependencies : [idra_dep[variant], m_dep, sim_geometry_dep]), timeout : 600)
endforeach
# A net placed on nodes (issue 16): config/nets/bench_wide.ini replayed by one process and by
# 1, 2 and 4 idra-core --node processes (udpm in the script's own namespace); needs the simulator
# to record its log. Prints the README's scale table, writes BUILD/dist_bench.json.
if get_option('tools') and get_option('sim')
  benchmark('dist_scale', find_program('dist_bench.sh'), args : ['--build', meson.project_build_root()],
    timeout : 900, verbose : true)
endif
