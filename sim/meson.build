# sim/: the NAO simulator idra-sim and the pure geometry it shares with the
# test-only toy worlds.

# idra_sim_geometry: shapes and NAO kinematics, C11 + libm, no ODE/GL/LCM.
# Tests anywhere link it through sim_geometry_dep (include "shapes.h",
# "nao_kinematics.h").
sim_geometry_lib = static_library('idra_sim_geometry', 'shapes.c', 'nao_kinematics.c',
  dependencies : m_dep)
sim_geometry_dep = declare_dependency(link_with : sim_geometry_lib,
  include_directories : include_directories('.'), dependencies : m_dep)
