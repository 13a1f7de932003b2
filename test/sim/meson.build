# Tests of sim/: the pure geometry always; the simulator's own suites when it is built.
sim_cmocka_dep = dependency('cmocka')
# Under LeakSanitizer (scripts/test.sh) Mesa's own per-context leftovers are suppressed.
sim_test_env = ['LSAN_OPTIONS=suppressions=' + meson.current_source_dir() / 'lsan.supp']
foreach suite_name : ['shapes', 'nao_kinematics']
  test(suite_name, executable('test_' + suite_name, 'test_' + suite_name + '.c',
    dependencies : [sim_geometry_dep, sim_cmocka_dep]), suite : 'sim')
endforeach

if get_option('tools')
  # The scene library alone (no simulator): scene files through tools/common's INI front end.
  test('scene', executable('test_scene', 'test_scene.c', dependencies : [scene_dep, sim_cmocka_dep],
      c_args : ['-DSCENE_DIR="' + meson.project_source_root() / 'config' / 'scenes' + '"']),
    suite : 'sim')
  test('lcm_msgs', executable('test_msgs', 'test_msgs.c', dependencies : [idra_msgs_dep, sim_cmocka_dep]),
    suite : 'sim')
endif

if get_option('tools') and get_option('sim')
  test('sim_engine', executable('test_sim', 'test_sim.c',
      dependencies : [sim_core_dep, sim_cmocka_dep],
      c_args : ['-DSCENE_DIR="' + meson.project_source_root() / 'config' / 'scenes' + '"', '-D_GNU_SOURCE']),
    suite : 'sim', timeout : 300, env : sim_test_env)
endif

if get_option('tools') and get_option('sim')
  sim_controller = executable('controller', 'controller.c', dependencies : idra_msgs_dep)
  test('sim_e2e_udpm', find_program('e2e_test.sh'),
    args : [idra_sim_exe, sim_controller, meson.project_source_root() / 'config' / 'scenes' / 'exp2.ini'],
    suite : 'sim', timeout : 120, is_parallel : false, env : sim_test_env)
  test('sim_cli', find_program('cli_test.sh'),
    args : [idra_sim_exe, meson.project_source_root() / 'config' / 'scenes'],
    suite : 'sim', timeout : 60, env : sim_test_env)
endif

# The experiment-1 variant suite: its scenes load, split.ini matches the folder, and the
# generator reproduces the committed files from the committed seed.
variants_python = find_program('python3', required : false)
if get_option('tools') and get_option('sim') and variants_python.found()
  test('sim_variants', find_program('variants_test.sh'),
    args : [idra_sim_exe, meson.project_source_root() / 'config' / 'scenes' / 'variants',
      meson.project_source_root() / 'scripts' / 'make_exp1_variants.py', variants_python.full_path()],
    suite : 'sim', timeout : 120, env : sim_test_env)
endif
