# Host glue shared by the programs in tools/ (and sim/): INI documents with
# file:line diagnostics and typed values, atomic saving of state.
inih_dep = dependency('inih')
host_common_lib = static_library('idra_host_common', 'ini_doc.c', 'ini_values.c', 'atomic_file.c',
  'exp1_metrics.c',
  dependencies : [inih_dep, m_dep])
host_common_dep = declare_dependency(link_with : host_common_lib,
  include_directories : include_directories('.'), dependencies : [inih_dep, m_dep])

# The key tables (keys.c, param_keys.c) convert to idra_s: one library per
# scalar build, so the tests cover both; host_keys_dep_selected for -Dscalar.
host_keys_dep = {}
foreach variant : ['fixed', 'float']
  keys_lib = static_library('idra_host_keys_' + variant, 'keys.c', 'param_keys.c',
    dependencies : [host_common_dep, idra_dep[variant]])
  host_keys_dep += {variant : declare_dependency(link_with : keys_lib,
    dependencies : [host_common_dep, idra_dep[variant]])}
endforeach
host_keys_dep_selected = host_keys_dep[get_option('scalar')]
