kmeans_sim_exe = executable('idra-kmeans-sim', 'main.c',
  dependencies : idra_dep_selected,
  install : true)
