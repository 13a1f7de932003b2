# Tests of sim/: the pure geometry always; the simulator's own suites when it is built.
sim_cmocka_dep = dependency('cmocka')
foreach suite_name : ['shapes', 'nao_kinematics']
  test(suite_name, executable('test_' + suite_name, 'test_' + suite_name + '.c',
    dependencies : [sim_geometry_dep, sim_cmocka_dep]), suite : 'sim')
endforeach
