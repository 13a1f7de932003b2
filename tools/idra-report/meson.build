# idra-report: experiment logs -> metrics JSON + CSV (reads scenes with the simulator's loader).
if get_option('sim')
  idra_report_exe = executable('idra-report', 'main.c',
    dependencies : [idra_core_host_dep, idra_msgs_dep, sim_core_dep],
    install : true)
endif
