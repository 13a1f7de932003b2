# libidra: the portable core, built twice from the same sources.
#   idra        Q16.16 fixed point (the default the tools link)
#   idra_float  float reference
# Each variant gets its own generated idra/config.h so that a consumer's
# idra_s always matches the archive it links.

idra_sources = files(
  'src/status.c',
  'src/arena.c',
  'src/scalar.c',
  'src/rng.c',
  'src/vec.c',
  'src/primitives.c',
  'src/profile.c',
  'src/behavior.c',
  'src/ica.c',
  'src/kmeans.c',
  'src/ontogenetic.c',
  'src/filters.c',
  'src/phylogenetic.c',
  'src/gaze.c',
  'src/im.c',
  'src/net.c',
  'src/crc32.c',
  'src/persist.c',
  'src/motor.c',
  'src/agent.c',
)

idra_public_headers = files(
  'include/idra/arena.h',
  'include/idra/behavior.h',
  'include/idra/ica.h',
  'include/idra/kmeans.h',
  'include/idra/ontogenetic.h',
  'include/idra/primitives.h',
  'include/idra/profile.h',
  'include/idra/rng.h',
  'include/idra/scalar.h',
  'include/idra/signal.h',
  'include/idra/status.h',
  'include/idra/vec.h',
  'include/idra/filters.h',
  'include/idra/phylogenetic.h',
  'include/idra/gaze.h',
  'include/idra/im.h',
  'include/idra/net.h',
  'include/idra/crc32.h',
  'include/idra/persist.h',
  'include/idra/motor.h',
  'include/idra/agent.h',
)
install_headers(idra_public_headers, subdir : 'idra')

idra_inc = include_directories('include')
config_h_in = files('config.h.in')
pkg = import('pkgconfig')

# idra_dep[variant] is what tests and tools use; idra_dep_selected follows -Dscalar.
idra_dep = {}
idra_lib = {}
# major, minor, patch of the project version (idra/config.h's IDRA_VERSION_*)
idra_version = meson.project_version().split('.')
# The network's module bound sizes the agent's structs: a bare-metal build keeps 16 (an idra_agent of
# 16 modules is 27 KB of a 128 KB STM32F405's RAM); a host build takes 32 (the scale bench's net has 21)
net_max_modules = get_option('net_max_modules')
if net_max_modules == 0
  net_max_modules = host_machine.system() == 'none' ? 16 : 32
endif
foreach variant : ['fixed', 'float']
  variant_conf = configuration_data()
  variant_conf.set('IDRA_NET_MAX_MODULES', net_max_modules)
  variant_conf.set10('IDRA_SCALAR_FIXED', variant == 'fixed')
  variant_conf.set_quoted('IDRA_SCALAR_NAME', variant)
  variant_conf.set('IDRA_VERSION_MAJOR', idra_version[0])
  variant_conf.set('IDRA_VERSION_MINOR', idra_version[1])
  variant_conf.set('IDRA_VERSION_PATCH', idra_version[2])
  variant_conf.set_quoted('IDRA_VERSION_STRING', meson.project_version())
  subdir(variant / 'idra')          # sets variant_config_h

  lib_name = variant == 'fixed' ? 'idra' : 'idra_float'
  lib = static_library(lib_name, idra_sources, variant_config_h,
    include_directories : [idra_inc, include_directories(variant)],
    dependencies : m_dep,
    install : true)
  idra_lib += {variant : lib}
  idra_dep += {variant : declare_dependency(link_with : lib,
    include_directories : [idra_inc, include_directories(variant)],
    sources : variant_config_h,
    dependencies : m_dep)}

  pkg.generate(lib,
    name : variant == 'fixed' ? 'idra' : 'idra-float',
    description : 'IDRA cognitive architecture core (' + variant + ' scalar build)',
    subdirs : ['.', 'idra-' + variant],
    libraries_private : variant == 'float' ? ['-lm'] : [])
endforeach

idra_dep_selected = idra_dep[get_option('scalar')]
