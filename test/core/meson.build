# idra-core and the experiments, end to end (scripts; udpm tests in their own network namespace).
lcm_junk = executable('lcm_junk', 'lcm_junk.c', dependencies : idra_msgs_dep)
# Under LeakSanitizer idra-sim's exit would report Mesa's per-context leftovers (not ours).
core_test_env = ['LSAN_OPTIONS=suppressions=' + meson.project_source_root() / 'test' / 'sim' / 'lsan.supp']
test('idra_core_config', find_program('config_test.sh'), args : [idra_core_exe, meson.project_source_root()],
  timeout : 60)
if get_option('sim')
  test('idra_core_daemon', find_program('daemon_test.sh'),
    args : [meson.project_build_root(), meson.project_source_root()],
    depends : [idra_core_exe, idra_sim_exe, idra_report_exe, lcm_junk], timeout : 300, is_parallel : false, env : core_test_env)
endif
if get_option('sim')
  test('experiment1_short', find_program('exp1_short_test.sh'),
    args : [meson.project_build_root(), meson.project_source_root()],
    depends : [idra_core_exe, idra_sim_exe, idra_report_exe], timeout : 300, is_parallel : false, env : core_test_env)
endif
# Experiment 2 end to end (~70 s natively); suite exp2_e2e so that the
# sanitized run of scripts/test.sh can leave it out (ICA training there is 10-20x slower).
if get_option('sim')
  test('experiment2_short', find_program('exp2_short_test.sh'),
    args : [meson.project_build_root(), meson.project_source_root()],
    depends : [idra_core_exe, idra_sim_exe, idra_report_exe], timeout : 400, is_parallel : false,
    env : core_test_env, suite : ['exp2_e2e'])
endif
# idra-sim --realtime (no lockstep) with idra-core: the loop keeps up and
# nothing is dropped (~25 s: a quick lockstep training, then 300 frames at 20 Hz).
if get_option('sim')
  test('realtime_loop', find_program('realtime_test.sh'),
    args : [meson.project_build_root(), meson.project_source_root()],
    depends : [idra_core_exe, idra_sim_exe, idra_report_exe], timeout : 180, is_parallel : false, env : core_test_env)
endif
