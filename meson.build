project('idra', 'c',
  version : '0.1.0',
  license : 'MIT',
  meson_version : '>= 0.63',
  default_options : ['c_std=c11', 'warning_level=3', 'buildtype=debugoptimized',
                     'default_library=static'])

cc = meson.get_compiler('c')

# Strict but portable: no -march unless asked for (benchmarks only).
add_project_arguments(cc.get_supported_arguments(
  '-Wshadow', '-Wstrict-prototypes', '-Wmissing-prototypes', '-Wcast-align',
  '-Wpointer-arith', '-Wvla', '-Wdouble-promotion', '-fno-math-errno'), language : 'c')
if get_option('native')
  add_project_arguments('-march=native', language : 'c')
endif

m_dep = cc.find_library('m', required : false)

subdir('lib')

# `meson test` runs every suite but 'experiments' (acceptance experiments that
# do not meet their targets yet, run with --setup experiments) and 'soak'
# (200,000 steps of idra-sim + idra-core, ~15 min: --setup soak --suite soak).
add_test_setup('default', exclude_suites : ['experiments', 'soak'], is_default : true)
add_test_setup('experiments', exclude_suites : ['soak'])
add_test_setup('soak', exclude_suites : ['experiments'])

# LCM message types (need liblcm) and the host glue of tools/common (INI
# documents, needs inih): host programs only. tools/common comes before sim/
# because sim/'s scene library reads INI files through it.
if get_option('tools')
  subdir('lcmtypes')
  subdir('tools/common')
endif
# sim/: the pure geometry library (sim_geometry_dep, for the simulator and for
# test toy worlds) whenever host code or the full tests build; the scene
# library (scene_dep) with -Dtools=true; the simulator itself only with
# -Dtools=true -Dsim=true.
if get_option('tools') or get_option('tests') == 'full'
  subdir('sim')
endif

if get_option('tools')
  subdir('tools')
endif

# Cortex-M4 cross builds run their tests on an emulated board (cross/).
if host_machine.system() == 'none' and get_option('tests') != 'none'
  subdir('cross')
endif
if get_option('tests') != 'none'
  subdir('test')
endif
if get_option('tests') == 'full'
  subdir('test/sim')
  if get_option('tools')
    subdir('test/core')
    if get_option('sim')
      subdir('test/view')
    endif
  endif
  if get_option('fuzz') and get_option('tools')
    subdir('test/fuzz')
  endif
  subdir('bench')
endif
