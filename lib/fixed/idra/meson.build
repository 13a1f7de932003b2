# Generated config header of one scalar variant (see lib/meson.build).
variant_config_h = configure_file(input : config_h_in, output : 'config.h',
  configuration : variant_conf,
  install_dir : get_option('includedir') / 'idra-' + variant / 'idra')
