# Every core suite runs against both scalar builds: test names end in
# _fixed or _float. The bit-exactness test has no CMocka dependency so that
# cross builds (aarch64 under qemu-user) can run it too.

bitexact_exe = executable('bitexact', 'bitexact.c', 'checksums.c',
  dependencies : idra_dep['fixed'])
test('bitexact_fixed', bitexact_exe, suite : 'core')

if get_option('tests') == 'full'
  cmocka_dep = dependency('cmocka')
  core_suites = ['status', 'arena', 'scalar', 'rng', 'vec', 'primitives', 'profile', 'behavior', 'ica']
  # Host helpers some suites share with the tools (signals, Amari index).
  tools_common_inc = include_directories('../tools/common')
  suite_sources = {'ica' : files('../tools/common/ica_eval.c')}
  foreach suite_name : core_suites
    foreach variant : ['fixed', 'float']
      exe = executable('test_' + suite_name + '_' + variant,
        'test_' + suite_name + '.c', suite_sources.get(suite_name, []),
        include_directories : tools_common_inc,
        dependencies : [idra_dep[variant], cmocka_dep, m_dep])
      test(suite_name + '_' + variant, exe, suite : ['core', variant], timeout : 120)
    endforeach
  endforeach
endif

# Host-side suites (tools/common and friends): built once, not per scalar.
if get_option('tests') == 'full' and get_option('tools')
  host_suites = {'ini_doc' : host_common_dep, 'atomic_file' : host_common_dep}
  foreach suite_name, suite_dep : host_suites
    exe = executable('test_' + suite_name, 'test_' + suite_name + '.c',
      dependencies : [suite_dep, cmocka_dep])
    test(suite_name, exe, suite : 'host')
  endforeach
endif

# idra-ica-demo (Appendix B) for both scalar builds, and its Fig. B.1 plot
# when Debian's python3 with matplotlib is there.
if get_option('tools') and get_option('tests') == 'full'
  foreach variant : ['fixed', 'float']
    test('ica_demo_help_' + variant, ica_demo_exe[variant], args : ['--help'], suite : ['tools', variant])
    test('ica_demo_' + variant, ica_demo_exe[variant],
      args : ['--seed', '1', '--max-amari', variant == 'fixed' ? '0.05' : '0.02'], suite : ['tools', variant])
    test('ica_demo_deflation_' + variant, ica_demo_exe[variant],
      args : ['--seed', '2', '--method', 'deflation', '--max-amari', variant == 'fixed' ? '0.05' : '0.02'],
      suite : ['tools', variant])
  endforeach
  plot_python = find_program('/usr/bin/python3', 'python3', required : false)
  if plot_python.found() and run_command(plot_python, '-c', 'import matplotlib', check : false).returncode() == 0
    test('plot_fig_b1', plot_python,
      args : [files('../tools/plot/fig_b1.py'), '--run', ica_demo_exe[get_option('scalar')],
              '--out', meson.current_build_dir() / 'fig_b1.png'],
      suite : 'tools', timeout : 120)
  endif
endif
