# Tests of sim/: the pure geometry always; the simulator's own suites when it is built.
sim_cmocka_dep = dependency('cmocka')
foreach suite_name : ['shapes', 'nao_kinematics']
  test(suite_name, executable('test_' + suite_name, 'test_' + suite_name + '.c',
    dependencies : [sim_geometry_dep, sim_cmocka_dep]), suite : 'sim')
endforeach

if get_option('tools') and get_option('sim')
  test('sim_engine', executable('test_sim', 'test_sim.c',
      dependencies : [sim_core_dep, sim_cmocka_dep],
      c_args : ['-DSCENE_DIR="' + meson.project_source_root() / 'config' / 'scenes' + '"', '-D_GNU_SOURCE']),
    suite : 'sim', timeout : 300)
endif
