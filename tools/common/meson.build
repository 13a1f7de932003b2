# Host glue shared by the programs in tools/ (and sim/): INI documents with
# file:line diagnostics and typed values, atomic saving of state.
inih_dep = dependency('inih')
host_common_lib = static_library('idra_host_common', 'ini_doc.c', 'ini_values.c', 'atomic_file.c',
  'exp1_metrics.c',
  dependencies : [inih_dep, m_dep])
host_common_dep = declare_dependency(link_with : host_common_lib,
  include_directories : include_directories('.'), dependencies : [inih_dep, m_dep])
