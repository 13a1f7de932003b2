# idra-core, the daemon (configuration, bind check, LCM loop, saved state, replay).
idra_core_lib = static_library('idra_core_host', 'config.c', 'engine.c', 'report_net.c',
  dependencies : [host_keys_dep_selected, m_dep])
idra_core_host_dep = declare_dependency(link_with : idra_core_lib, include_directories : include_directories('.'),
  dependencies : [host_keys_dep_selected, m_dep])
idra_core_exe = executable('idra-core', 'main.c',
  dependencies : [idra_core_host_dep, idra_msgs_dep],
  install : true)
