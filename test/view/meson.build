# idra-view: the headless frames (every stage, the sanitized one too) and the
# window under Xvfb equal to them (suite x11: Qt's allocations are not ours to
# leak-check, so the sanitized stage leaves it out), and live over udpm in a private
# network namespace. ~10 s each natively.
foreach t : [['view_headless', 'headless', []], ['view_window', 'window', ['x11']], ['view_live', 'live', []]]
  test(t[0], find_program('view_test.sh'), args : [meson.project_build_root(), meson.project_source_root(), t[1]],
    depends : [idra_view_exe, idra_run_exe, idra_core_exe, idra_sim_exe, idra_report_exe], timeout : 300,
    is_parallel : false, env : core_test_env, suite : t[2])
endforeach
