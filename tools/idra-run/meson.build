# idra-run: one session of the simulator and the daemon in one process, on
# one memq:// LCM handle, logging what goes by (the sweeps' lossless runner).
# Links the -Dscalar variant, like idra-core.
if get_option('sim')
  idra_run_exe = executable('idra-run', 'main.c',
    dependencies : [idra_core_app_dep, sim_core_dep],
    install : true)
endif
