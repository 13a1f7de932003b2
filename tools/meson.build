# Host programs. Each lives in its own folder; they link the scalar build
# chosen by -Dscalar (idra_dep_selected).
subdir('common')
subdir('ica-demo')
subdir('kmeans-sim')
subdir('idra-core')
subdir('idra-report')
subdir('behavior-sim')
