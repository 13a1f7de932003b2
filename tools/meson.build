# Host programs. Each lives in its own folder; they link the scalar build
# chosen by -Dscalar (idra_dep_selected). tools/common (host_common_dep) is
# built from the top meson.build, before sim/, which uses it.
subdir('ica-demo')
subdir('kmeans-sim')
subdir('idra-core')
subdir('idra-report')
subdir('idra-run')
if get_option('sim') # OpenCV (and C++) come with the simulator's dependencies
  subdir('idra-view')
endif
subdir('behavior-sim')
