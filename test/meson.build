# Every core suite runs against both scalar builds: test names end in
# _fixed or _float. The bit-exactness test has no CMocka dependency so that
# cross builds (aarch64 under qemu-user) can run it too.

bitexact_exe = executable('bitexact', 'bitexact.c', 'checksums.c',
  dependencies : idra_dep['fixed'])
test('bitexact_fixed', bitexact_exe, suite : 'core')

if get_option('tests') == 'full'
  cmocka_dep = dependency('cmocka')
  core_suites = ['status', 'arena', 'scalar', 'rng', 'vec', 'primitives', 'profile',
                 'kmeans', 'ontogenetic']
  foreach suite_name : core_suites
    foreach variant : ['fixed', 'float']
      exe = executable('test_' + suite_name + '_' + variant,
        'test_' + suite_name + '.c',
        dependencies : [idra_dep[variant], cmocka_dep, m_dep])
      test(suite_name + '_' + variant, exe, suite : ['core', variant], timeout : 120)
    endforeach
  endforeach
endif

# Command-line tools, run as a user would (tools/ is built only with -Dtools=true).
if get_option('tools') and get_option('tests') == 'full'
  sh = find_program('sh')
  tool_script = files('tool_kmeans_sim.sh')
  foreach mode : ['help', 'online', 'batch', 'bad-args']
    test('kmeans_sim_' + mode.underscorify(), sh, args : [tool_script, mode, kmeans_sim_exe], suite : 'tools')
  endforeach
  # The Fig. C.2 plot needs Debian's python3-matplotlib (a PATH python may lack it).
  pymod = import('python')
  py_plot = pymod.find_installation('python3', modules : ['matplotlib'], required : false)
  if not py_plot.found()
    py_plot = pymod.find_installation('/usr/bin/python3', modules : ['matplotlib'], required : false)
  endif
  if py_plot.found()
    test('kmeans_sim_plot', sh, args : [tool_script, 'plot', kmeans_sim_exe, py_plot.full_path(),
      files('../tools/plot/kmeans_sim.py')], suite : 'tools', timeout : 120)
  endif
endif
