# idra-ica-demo (Appendix B, Fig. B.1). Built for both scalar variants so the
# test suite covers both: 'idra-ica-demo' links the -Dscalar build, the other
# one is 'idra-ica-demo-<variant>' (not installed).
ica_demo_exe = {}
foreach variant : ['fixed', 'float']
  selected = variant == get_option('scalar')
  ica_demo_exe += {variant : executable(selected ? 'idra-ica-demo' : 'idra-ica-demo-' + variant,
    'main.c', '../common/ica_eval.c',
    include_directories : include_directories('../common'),
    dependencies : [idra_dep[variant], m_dep],
    install : selected)}
endforeach
