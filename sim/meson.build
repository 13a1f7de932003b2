# sim/: the NAO simulator idra-sim and the pure geometry it shares with the
# test-only toy worlds.

# idra_sim_geometry: shapes and NAO kinematics, C11 + libm, no ODE/GL/LCM.
# Tests anywhere link it through sim_geometry_dep (include "shapes.h",
# "nao_kinematics.h").
sim_geometry_lib = static_library('idra_sim_geometry', 'shapes.c', 'nao_kinematics.c',
  dependencies : m_dep)
sim_geometry_dep = declare_dependency(link_with : sim_geometry_lib,
  include_directories : include_directories('.'), dependencies : m_dep)

# idra_scene: scene files (scene.h) read through tools/common's ini_doc /
# ini_values, and the scene geometry; no ODE, OSMesa or OpenCV, so that
# idra-report can read scenes without the simulator (board images are
# decoded by the simulator, scene_images.c).
if get_option('tools')
  scene_lib = static_library('idra_scene', 'scene.c', 'ini_repeat.c',
    dependencies : [sim_geometry_dep, host_common_dep, m_dep])
  scene_dep = declare_dependency(link_with : scene_lib,
    include_directories : include_directories('.'), dependencies : [sim_geometry_dep, host_common_dep, m_dep])
endif

if get_option('tools') and get_option('sim')
  add_languages('cpp', native : false, required : true)
  ode_dep = dependency('ode')
  ccd_dep = dependency('ccd')
  osmesa_dep = dependency('osmesa') # -lOSMesa only: never -lGL (NOTES.md)
  opencv_dep = dependency('opencv4')

  # idra_sim_core: everything of idra-sim but main(), for the tests and benchmarks.
  sim_core_lib = static_library('idra_sim_core', 'scene_images.c', 'model.c', 'contact.c', 'render.c', 'sim.c',
    'sim_lcm.c', 'sim_app.c', 'image_io.cpp',
    dependencies : [scene_dep, idra_dep_selected, idra_msgs_dep, ode_dep, ccd_dep, osmesa_dep, opencv_dep, m_dep])
  sim_core_dep = declare_dependency(link_with : sim_core_lib,
    dependencies : [scene_dep, idra_dep_selected, idra_msgs_dep, ode_dep, ccd_dep, osmesa_dep, opencv_dep, m_dep])
  idra_sim_exe = executable('idra-sim', 'main.c', dependencies : sim_core_dep, install : true)
endif
