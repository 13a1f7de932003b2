behavior_sim_exe = executable('idra-behavior-sim', 'main.c',
  dependencies : [idra_dep_selected, m_dep],
  install : true)
