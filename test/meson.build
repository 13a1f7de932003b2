# Every core suite runs against both scalar builds: test names end in
# _fixed or _float. The bit-exactness test has no CMocka dependency so that
# cross builds (aarch64 under qemu-user) can run it too.

bitexact_exe = executable('bitexact', 'bitexact.c', 'checksums.c',
  dependencies : idra_dep['fixed'])
test('bitexact_fixed', bitexact_exe, suite : 'core')

if get_option('tests') == 'full'
  cmocka_dep = dependency('cmocka')
  core_suites = ['status', 'arena', 'scalar', 'rng', 'vec', 'primitives', 'profile', 'gaze', 'phylogenetic']
  foreach suite_name : core_suites
    foreach variant : ['fixed', 'float']
      exe = executable('test_' + suite_name + '_' + variant,
        'test_' + suite_name + '.c',
        dependencies : [idra_dep[variant], cmocka_dep, m_dep])
      test(suite_name + '_' + variant, exe, suite : ['core', variant], timeout : 120)
    endforeach
  endforeach

  # Suites checked against OpenCV: OpenCV 4 has no C API, so cv_ref.cpp wraps
  # it behind a C interface. C++ and OpenCV are test-only, never core. Test
  # frames are drawn with the shapes of sim/shapes (sim_geometry_dep).
  add_languages('cpp', native : false, required : true)
  opencv_dep = dependency('opencv4', include_type : 'system')
  cv_ref = static_library('cv_ref', 'cv_ref.cpp', dependencies : opencv_dep)
  opencv_suites = ['filters']
  foreach suite_name : opencv_suites
    foreach variant : ['fixed', 'float']
      exe = executable('test_' + suite_name + '_' + variant,
        'test_' + suite_name + '.c',
        link_with : cv_ref,
        dependencies : [idra_dep[variant], cmocka_dep, m_dep, opencv_dep, sim_geometry_dep])
      test(suite_name + '_' + variant, exe, suite : ['core', variant], timeout : 120)
    endforeach
  endforeach
endif

# The experiment-1 toy world (test-only, shapes from sim/shapes) and the
# suites that render through it.
if get_option('tests') == 'full'
  toyworld_exp1 = static_library('toyworld_exp1', 'toyworld_exp1.c', dependencies : sim_geometry_dep)
  foreach suite_name : ['toyworld_exp1']
    foreach variant : ['fixed', 'float']
      exe = executable('test_' + suite_name + '_' + variant, 'test_' + suite_name + '.c',
        link_with : toyworld_exp1,
        dependencies : [idra_dep[variant], cmocka_dep, m_dep, sim_geometry_dep])
      test(suite_name + '_' + variant, exe, suite : ['core', variant], timeout : 300)
    endforeach
  endforeach
endif
