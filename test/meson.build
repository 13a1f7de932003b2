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
