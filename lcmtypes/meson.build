# LCM message types of package idra. lcm-gen runs at build time (recipe in
# ../shared/NOTES.md); consumers include "lcmtypes/idra_<type>.h" and
# "idra_msgs.h" (checked decoding) through idra_msgs_dep.
lcm_dep = dependency('lcm')
lcm_gen = find_program('lcm-gen')

lcm_files = files('image_t.lcm', 'joint_state_t.lcm', 'motor_command_t.lcm', 'joint_command_t.lcm',
  'scene_command_t.lcm', 'sim_truth_t.lcm', 'status_t.lcm', 'module_link_t.lcm', 'node_step_t.lcm',
  'node_links_t.lcm')
lcm_type_names = ['image_t', 'joint_state_t', 'motor_command_t', 'joint_command_t', 'scene_command_t',
  'sim_truth_t', 'im_status_t', 'peer_status_t', 'status_t', 'module_link_t', 'node_step_t', 'node_links_t']
lcm_outputs = []
foreach t : lcm_type_names
  lcm_outputs += ['idra_' + t + '.c', 'idra_' + t + '.h']
endforeach

lcmtypes_c = custom_target('lcmtypes_c',
  input : lcm_files,
  output : lcm_outputs,
  command : [lcm_gen, '-c', '--c-cpath', '@OUTDIR@', '--c-hpath', '@OUTDIR@', '--cinclude', 'lcmtypes', '@INPUT@'])

lcmtypes_h = []
foreach i : range(1, lcm_outputs.length(), 2)
  lcmtypes_h += lcmtypes_c[i]
endforeach

# Generated code is not ours to keep warning-free.
lcmtypes_gen_lib = static_library('idra_lcmtypes', lcmtypes_c,
  include_directories : include_directories('..'),
  dependencies : lcm_dep,
  override_options : ['warning_level=0', 'werror=false'],
  c_args : ['-w'])

lcmtypes_inc = include_directories('.', '..')
idra_msgs_lib = static_library('idra_msgs', 'idra_msgs.c', 'lcm_url.c', 'log_reader.c', 'process_log.c', lcmtypes_h,
  include_directories : lcmtypes_inc, link_with : lcmtypes_gen_lib, dependencies : lcm_dep)
idra_msgs_dep = declare_dependency(link_with : [idra_msgs_lib, lcmtypes_gen_lib],
  include_directories : lcmtypes_inc, sources : lcmtypes_h, dependencies : lcm_dep)

# Java classes and a types jar for lcm-spy, when a JDK is there (see README.md).
javac = find_program('javac', required : false)
jar_prog = find_program('jar', required : false)
lcm_jar = '/usr/share/java/lcm.jar'
if javac.found() and jar_prog.found() and import('fs').exists(lcm_jar)
  lcmtypes_jar = custom_target('idra_lcmtypes_jar',
    input : lcm_files,
    output : 'idra_lcmtypes.jar',
    command : [find_program('build_jar.sh'), lcm_gen, javac, jar_prog, lcm_jar, '@OUTPUT@', '@PRIVATE_DIR@', '@INPUT@'],
    build_by_default : true)
endif
