# idra-core and the experiments, end to end (scripts; udpm tests in their own network namespace).
lcm_junk = executable('lcm_junk', 'lcm_junk.c', dependencies : idra_msgs_dep)
# A log copy with one forged far-future step (daemon_test.sh).
lcm_forge = executable('lcm_forge', 'lcm_forge.c', dependencies : idra_msgs_dep)
# The learning steps of a log: duplicates and gaps of the status seq (soak_test.sh).
lcm_steps = executable('lcm_steps', 'lcm_steps.c', dependencies : idra_msgs_dep)
# Under LeakSanitizer idra-sim's exit would report Mesa's per-context leftovers (not ours).
core_test_env = ['LSAN_OPTIONS=suppressions=' + meson.project_source_root() / 'test' / 'sim' / 'lsan.supp']
test('idra_core_config', find_program('config_test.sh'), args : [idra_core_exe, meson.project_source_root()],
  timeout : 60)
# Experiment files: the shipped ones load, broken ones get file:line errors.
test('experiment_files', find_program('experiment_file_test.sh'), args : [idra_report_exe, meson.project_source_root()],
  timeout : 60)
# Every key of every table reaches the agent's parameter structs, both scalar builds.
cmocka_dep_core = dependency('cmocka')
foreach variant : ['fixed', 'float']
  test('config_keys_' + variant, executable('test_config_keys_' + variant, 'test_config_keys.c',
      dependencies : [idra_core_host_deps[variant], cmocka_dep_core]),
    args : [meson.project_source_root()], timeout : 300)
endforeach
# The scripts that drive idra-sim with idra-core (args: build root, source root), one at a time.
#   daemon: training, saved state, hostile traffic, restarts, replay;
#   experiment2_short (~70 s natively) is in suite exp2_e2e so that the sanitized run of
#   scripts/test.sh can leave it out (ICA training there is 10-20x slower);
#   realtime_loop: idra-sim --realtime (no lockstep) with idra-core, the loop keeps up and
#   nothing is dropped (~25 s: a quick lockstep training, then 300 frames at 20 Hz);
#   variants_short: two suite variants (development and held-out, targets circle and
#   hexagon) through experiment.sh FILE --fast --short, then idra-report suite (~15 s);
#   runner_same_exp1/exp2: idra-run and the three processes over udpm give byte-identical
#   trained states and commands on a short seed (~15 s / ~25 s natively; exp2's trainings
#   are in suite exp2_e2e, too slow sanitized);
#   dist_same_commands: a net placed on 1, 2 and 3 nodes (separate idra-core --node
#   processes, links over udpm in the test's own namespace) replays an experiment-1 and an
#   experiment-2 log with the single process's commands, and a stopped node is reported
#   (~20-60 s natively); dist_live: experiment 1 on two nodes with idra-sim in lockstep
#   gives idra-run's commands (~15 s); dist_bridge: the same on three nodes, each in its own
#   network namespace on a private bridge with ttl=1, the same metrics (~15 s). Suite
#   dist_e2e: native only (scripts/test.sh leaves it out of the sanitized run, whose time
#   is tight).
if get_option('sim')
  foreach t : [
      ['runner_same_exp1', 'runner_test.sh', 300, [], ['exp1']],
      ['runner_same_exp2', 'runner_test.sh', 300, ['exp2_e2e'], ['exp2']],
      ['dist_same_commands', 'dist_test.sh', 300, ['dist_e2e'], []],
      ['dist_live', 'dist_live_test.sh', 300, ['dist_e2e'], []],
      ['dist_bridge', 'dist_bridge_test.sh', 300, ['dist_e2e'], []],
      ['idra_core_daemon', 'daemon_test.sh', 300, [], []],
      ['experiment1_short', 'exp1_short_test.sh', 300, [], []],
      ['experiment2_short', 'exp2_short_test.sh', 400, ['exp2_e2e'], []],
      ['realtime_loop', 'realtime_test.sh', 180, [], []],
      ['variants_short', 'variants_short_test.sh', 300, ['variants_e2e'], []],
      # soak: 200,000 steps of experiment 2 with saves, SIGUSR1 and a simulator restart
      # (RSS, fds, every step learned once); the short variant's exp2 trainings keep it out
      # of the sanitized stage (exp2_e2e)
      ['soak_short', 'soak_test.sh', 300, ['exp2_e2e'], ['10000', '4000']],
      ['soak', 'soak_test.sh', 3600, ['soak'], ['200000', '10000']]]
    test(t[0], find_program(t[1]), args : [meson.project_build_root(), meson.project_source_root()] + t[4],
      depends : [idra_core_exe, idra_sim_exe, idra_report_exe, idra_run_exe, lcm_junk, lcm_forge, lcm_steps], timeout : t[2], is_parallel : false,
      env : core_test_env, suite : t[3])
  endforeach
endif
# Stock LCM tools: lcm-logplayer into a live idra-core (udpm, own namespace), and the
# types jar decoding a log as lcm-spy would (when a JDK built the jar).
if get_option('sim')
  test('lcm_logplayer', find_program('logplayer_test.sh'), args : [meson.project_build_root(), meson.project_source_root()],
    depends : [idra_core_exe, idra_sim_exe, idra_report_exe], timeout : 300, is_parallel : false, env : core_test_env)
  if is_variable('lcmtypes_jar')
    test('lcm_java_decode', find_program('java_decode_test.sh'),
      args : [meson.project_build_root(), meson.project_source_root(), lcmtypes_jar.full_path()],
      depends : [lcmtypes_jar, idra_run_exe, idra_report_exe], timeout : 300, is_parallel : false, env : core_test_env)
  endif
endif
