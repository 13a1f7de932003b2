# idra-core, the daemon (configuration, bind check, LCM loop, saved state, replay).
# The host library is built for both scalar variants so that the key-table
# test (test/core/test_config_keys.c) runs on both; the program links -Dscalar's.
idra_core_host_deps = {}
foreach variant : ['fixed', 'float']
  lib = static_library('idra_core_host_' + variant, 'config.c', 'engine.c', 'placement.c', 'report_net.c',
    dependencies : [host_keys_dep[variant], m_dep])
  idra_core_host_deps += {variant : declare_dependency(link_with : lib, include_directories : include_directories('.'),
    dependencies : [host_keys_dep[variant], m_dep])}
endforeach
idra_core_host_dep = idra_core_host_deps[get_option('scalar')]
# core_app: the daemon as a step function (idra-core's loop, idra-run's).
idra_core_app_lib = static_library('idra_core_app', 'core_app.c', 'core_node.c',
  dependencies : [idra_core_host_dep, idra_msgs_dep])
idra_core_app_dep = declare_dependency(link_with : idra_core_app_lib, include_directories : include_directories('.'),
  dependencies : [idra_core_host_dep, idra_msgs_dep])
idra_core_exe = executable('idra-core', 'main.c', 'dump_state.c',
  dependencies : idra_core_app_dep,
  install : true)
