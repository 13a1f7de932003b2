# idra-report: experiment logs -> metrics JSON + CSV. It reads scenes with the
# scene library (scene_dep), not the simulator: no ODE, OSMesa or OpenCV, and
# it builds with -Dsim=false too.
idra_report_exe = executable('idra-report', 'main.c', 'experiment.c', 'suite.c', 'merge.c', 'commands.c',
  dependencies : [idra_core_host_dep, idra_msgs_dep, scene_dep],
  install : true)
