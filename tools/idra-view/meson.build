# idra-view: the live viewer and its headless twin (OpenCV highgui, Qt5
# backend on Debian 12; the headless path opens no window).
idra_view_exe = executable('idra-view', 'main.cpp', 'view_compose.cpp', 'view_model.c', 'view_filter.c', 'view_config.c',
  dependencies : [idra_core_host_dep, idra_msgs_dep, dependency('opencv4'), dependency('threads')],
  install : true)
