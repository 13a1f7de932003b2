# Every core suite runs against both scalar builds: test names end in
# _fixed or _float. The bit-exactness test has no CMocka dependency so that
# cross builds (aarch64 under qemu-user) can run it too.

if host_machine.system() == 'none'
  # Cortex-M4: a bare-metal image on the emulated mps2-an386 (cross/meson.build).
  bitexact_exe = executable('bitexact', 'bitexact.c', 'checksums.c', name_suffix : 'elf',
    dependencies : [idra_dep['fixed'], board_dep['mps2-an386']])
  test('bitexact_fixed', qemu_system_arm, suite : 'core', timeout : 120,
    args : board_qemu['mps2-an386'] + ['-semihosting-config', board_semihosting, '-kernel', bitexact_exe])
else
  bitexact_exe = executable('bitexact', 'bitexact.c', 'checksums.c',
    dependencies : idra_dep['fixed'])
  test('bitexact_fixed', bitexact_exe, suite : 'core')
endif

# The experiment-1 (gray and spectrum feeds) and -2 agents replayed through
# the library alone (agent_replay.c): a native build trains them
# (test/exp*_state.bin, at build time); the native build, and a cross build
# given those states (-Dreplay_states=DIR), replay them and check the
# command-stream checksums pinned on x86-64. exp1 also with --rgb565: its
# frames in a camera's RGB565 double buffer, read in place (pinned too).
replay_sources = files('agent_replay.c', 'replay_world.c', 'exp2_agent.c')
if host_machine.system() == 'none'
  replay_exe = executable('agent_replay', replay_sources, name_suffix : 'elf',
    dependencies : [idra_dep['fixed'], board_dep['mps2-an386']])
else
  replay_exe = executable('agent_replay', replay_sources, dependencies : idra_dep['fixed'])
endif
replay_states = get_option('replay_states')
replay_state_files = {}
foreach agent : ['exp1', 'exp2', 'exp1s']
  if not meson.is_cross_build()
    state = custom_target(agent + '_state', output : agent + '_state.bin', build_by_default : true,
      command : [replay_exe, agent, 'train', '@OUTPUT@'])
    replay_state_files += {agent : state}
    test('replay_' + agent + '_fixed', replay_exe, args : [agent, 'run', state], suite : 'core')
    test('replay_' + agent + '_in_place', replay_exe, args : [agent, 'run', state, '--in-place'], suite : 'core')
    if agent == 'exp1'
      test('replay_exp1_rgb565', replay_exe, args : [agent, 'run', state, '--rgb565'], suite : 'core')
      test('replay_exp1_rgb565_in_place', replay_exe, args : [agent, 'run', state, '--rgb565', '--in-place'],
        suite : 'core')
    endif
  elif replay_states != ''
    foreach variant : agent == 'exp1' ? ['', '_rgb565'] : ['']
      run_args = [agent, 'run', replay_states / agent + '_state.bin'] + (variant == '' ? [] : ['--rgb565'])
      if host_machine.system() == 'none'
        test('replay_' + agent + variant + '_fixed', qemu_system_arm, suite : 'core', timeout : 300,
          args : board_qemu['mps2-an386'] + ['-semihosting-config',
            board_semihosting + ',arg=agent_replay,arg=' + ',arg='.join(run_args), '-kernel', replay_exe])
      else
        test('replay_' + agent + variant + '_fixed', replay_exe, args : run_args, suite : 'core')
      endif
    endforeach
  endif
endforeach
# The experiment-1 agents (gray and spectrum feeds) open loop on the inputs
# of a recorded log (issue 18's host parity): a native build with the
# simulator records `scripts/experiment.sh exp1 --fast --short --seed 0` at
# build time (record_exp1_frames.sh, 4 s) and keeps 300 of its camera frames,
# every 4th step of the phases A, B, A (test/log_frames:
# exp1_log_frames.bin, 17 MB), then replays them (AGENT_log.json: the x86-64
# checksums of the inputs, the command stream and the signals). Each
# platform replays the same frames (--frames; a board reads them over
# semihosting) and fails unless its checksums equal x86-64's (--expect).
# The experiment-2 agent likewise on a recorded experiment-2 session's
# camera frames and right-arm joint states, step by step
# (record_exp2_inputs.sh, 8 s: idra-run trains seed 0 as `experiment.sh
# exp2 --fast` does but on fewer samples, then runs 300 steps in run mode
# logging every channel; log_frames --joints: exp2_log_frames.bin, 17 MB, and
# exp2_log_joints.bin, 4 idra_s a step; exp2 does not fit netduinoplus2).
# Sanitized builds skip the recording.
replay_log_frames = 'exp1_log_frames.bin'
replay_log_exp2 = ['exp2_log_frames.bin', 'exp2_log_joints.bin']
if not meson.is_cross_build() and get_option('tools') and get_option('sim') and get_option('b_sanitize') == 'none'
  log_frames_exe = executable('log_frames', 'log_frames.c', dependencies : [idra_msgs_dep, idra_dep['fixed']])
  log_frames = custom_target('exp1_log_frames', output : replay_log_frames, build_by_default : true,
    depends : [idra_run_exe, idra_core_exe, idra_sim_exe, idra_report_exe],
    depend_files : files('../scripts/experiment.sh', '../config/experiments/exp1.ini', '../config/robots/nao_sim.ini',
                         '../config/nets/exp1.ini', '../config/scenes/exp1.ini'),
    command : [find_program('record_exp1_frames.sh'), meson.project_source_root(), meson.project_build_root(),
               log_frames_exe, '@OUTPUT@', '300', '4'])
  foreach agent : ['exp1', 'exp1s']
    log_json = custom_target(agent + '_log_json', output : agent + '_log.json', build_by_default : true,
      capture : true, command : [replay_exe, agent, 'run', replay_state_files[agent], '--frames', log_frames])
    test('replay_' + agent + '_log_in_place', replay_exe, suite : 'core',
      args : [agent, 'run', replay_state_files[agent], '--in-place', '--frames', log_frames, '--expect', log_json])
  endforeach
  # the same frames packed to RGB565 in the camera's double buffer (what netduinoplus2 replays)
  log_rgb565_json = custom_target('exp1_log_rgb565_json', output : 'exp1_log_rgb565.json', build_by_default : true,
    capture : true, command : [replay_exe, 'exp1', 'run', replay_state_files['exp1'], '--rgb565', '--frames', log_frames])
  test('replay_exp1_log_rgb565_in_place', replay_exe, suite : 'core',
    args : ['exp1', 'run', replay_state_files['exp1'], '--in-place', '--rgb565', '--frames', log_frames,
            '--expect', log_rgb565_json])
  exp2_inputs = custom_target('exp2_log_inputs', output : replay_log_exp2, build_by_default : true,
    depends : [idra_run_exe, idra_core_exe, idra_sim_exe],
    depend_files : files('../config/experiments/exp2.ini', '../config/robots/nao_sim.ini',
                         '../config/nets/exp2.ini', '../config/scenes/exp2.ini'),
    command : [find_program('record_exp2_inputs.sh'), meson.project_source_root(), meson.project_build_root(),
               log_frames_exe, '@OUTPUT0@', '@OUTPUT1@', '300', files('exp2_ball_in_view.ini')])
  exp2_json = custom_target('exp2_log_json', output : 'exp2_log.json', build_by_default : true, capture : true,
    command : [replay_exe, 'exp2', 'run', replay_state_files['exp2'], '--frames', exp2_inputs[0], '--joints', exp2_inputs[1]])
  test('replay_exp2_log_in_place', replay_exe, suite : 'core',
    args : ['exp2', 'run', replay_state_files['exp2'], '--in-place', '--frames', exp2_inputs[0], '--joints', exp2_inputs[1],
            '--expect', exp2_json, '--min-instinct-steps', '10'])
elif replay_states != ''
  # test name: agent, the native build's JSON line, extra arguments
  log_replays = {
    'replay_exp1_log_fixed' : ['exp1', 'exp1_log.json', []],
    'replay_exp1s_log_fixed' : ['exp1s', 'exp1s_log.json', []],
    'replay_exp2_log_fixed' : ['exp2', 'exp2_log.json', ['--joints', replay_states / replay_log_exp2[1]]],
    'replay_exp1_log_rgb565_fixed' : ['exp1', 'exp1_log_rgb565.json', ['--rgb565']],
  }
  foreach name, r : log_replays
    agent = r[0]
    log_args = [agent, 'run', replay_states / agent + '_state.bin', '--frames',
                replay_states / (agent == 'exp2' ? replay_log_exp2[0] : replay_log_frames)]
    log_args += r[2] + ['--expect', replay_states / r[1]]
    if host_machine.system() == 'none'
      test(name, qemu_system_arm, suite : 'core', timeout : 300,
        args : board_qemu['mps2-an386'] + ['-semihosting-config',
          board_semihosting + ',arg=agent_replay,arg=' + ',arg='.join(log_args), '-kernel', replay_exe])
    else
      test(name, replay_exe, args : log_args, suite : 'core')
    endif
  endforeach
endif
# An STM32F405's memory (cross/board/stm32f405-layout.ld): the experiment-1
# agent with its state linked into flash (cross/board/state_blob.S,
# assembled here so that a new state reassembles it) and read in place
# (IDRA_IM_STORAGE_IN_PLACE); the camera's RGB565 double buffer (2 x 38,400
# B) in SRAM, read in place; the arena split between the SRAM left (25 KiB:
# the log-polar tables and outputs) and the CCM (56 KiB: the ICA's and
# k-means' state and the rest; the stack takes the CCM's other 8 KiB). Linked for
# the real part (stm32f405.ld: overflowing it fails the build) and for
# QEMU's netduinoplus2 (netduinoplus2.ld, the same layout), which runs it.
if replay_states != '' and host_machine.system() == 'none'
  state_obj = custom_target('exp1_state_flash', output : 'exp1_state_flash.o',
    input : [files('../cross/board/state_blob.S'), replay_states / 'exp1_state.bin'],
    command : [meson.get_compiler('c').cmd_array(), '-mcpu=cortex-m4', '-mthumb', '-mfpu=fpv4-sp-d16',
               '-mfloat-abi=hard', '-DREPLAY_STATE_FILE="@INPUT1@"', '-c', '@INPUT0@', '-o', '@OUTPUT@'])
  stm32f405_args = ['-DREPLAY_STATE_IN_FLASH', '-DREPLAY_CAMERA_ONLY', '-DREPLAY_POOL_BYTES=25600',
                    '-DREPLAY_POOL_CCM_BYTES=57344']
  executable('agent_replay_stm32f405', replay_sources, state_obj, name_suffix : 'elf', build_by_default : true,
    c_args : stm32f405_args, dependencies : [idra_dep['fixed'], board_dep['stm32f405']],
    link_args : '-Wl,-Map=' + meson.current_build_dir() / 'agent_replay_stm32f405.map')
  replay_flash_exe = executable('agent_replay_netduinoplus2', replay_sources, state_obj, name_suffix : 'elf',
    c_args : stm32f405_args, dependencies : [idra_dep['fixed'], board_dep['netduinoplus2']])
  test('replay_exp1_netduinoplus2', qemu_system_arm, suite : 'core', timeout : 300,
    args : board_qemu['netduinoplus2'] + ['-semihosting-config',
      board_semihosting + ',arg=agent_replay,arg=exp1,arg=run,arg=flash,arg=--rgb565', '-kernel', replay_flash_exe])
  test('replay_exp1_log_netduinoplus2', qemu_system_arm, suite : 'core', timeout : 300,
    args : board_qemu['netduinoplus2'] + ['-semihosting-config',
      board_semihosting + ',arg=agent_replay,arg=exp1,arg=run,arg=flash,arg=--rgb565,arg=--frames,arg=' +
      replay_states / replay_log_frames + ',arg=--expect,arg=' + replay_states / 'exp1_log_rgb565.json',
      '-kernel', replay_flash_exe])
endif

if get_option('tests') == 'full'
  cmocka_dep = dependency('cmocka')
  # Host helpers some suites share with the tools (signals, Amari index).
  tools_common_inc = include_directories('../tools/common')
  suite_sources = {'ica' : files('../tools/common/ica_eval.c')}
  core_suites = ['status', 'arena', 'scalar', 'rng', 'vec', 'primitives', 'profile', 'behavior',
                 'ica', 'kmeans', 'ontogenetic', 'gaze', 'phylogenetic', 'im', 'net', 'persist']
  foreach suite_name : core_suites
    foreach variant : ['fixed', 'float']
      exe = executable('test_' + suite_name + '_' + variant,
        'test_' + suite_name + '.c', suite_sources.get(suite_name, []),
        include_directories : tools_common_inc,
        dependencies : [idra_dep[variant], cmocka_dep, m_dep])
      test(suite_name + '_' + variant, exe, suite : ['core', variant], timeout : 120)
    endforeach
  endforeach

  # Suites checked against OpenCV: OpenCV 4 has no C API, so cv_ref.cpp wraps
  # it behind a C interface. C++ and OpenCV are test-only, never core. Test
  # frames are drawn with the shapes of sim/shapes (sim_geometry_dep).
  add_languages('cpp', native : false, required : true)
  opencv_dep = dependency('opencv4', include_type : 'system')
  cv_ref = static_library('cv_ref', 'cv_ref.cpp', dependencies : opencv_dep)
  opencv_suites = ['filters']
  foreach suite_name : opencv_suites
    foreach variant : ['fixed', 'float']
      exe = executable('test_' + suite_name + '_' + variant,
        'test_' + suite_name + '.c',
        link_with : cv_ref,
        dependencies : [idra_dep[variant], cmocka_dep, m_dep, opencv_dep, sim_geometry_dep])
      test(suite_name + '_' + variant, exe, suite : ['core', variant], timeout : 120)
    endforeach
  endforeach
endif

# The experiment-1 toy world (test-only, shapes from sim/shapes) and the
# suites that render through it.
if get_option('tests') == 'full'
  toyworld_exp1 = static_library('toyworld_exp1', 'toyworld_exp1.c', dependencies : sim_geometry_dep)
  foreach suite_name : ['toyworld_exp1']
    foreach variant : ['fixed', 'float']
      exe = executable('test_' + suite_name + '_' + variant, 'test_' + suite_name + '.c', 'toy_walk.c',
        link_with : toyworld_exp1,
        dependencies : [idra_dep[variant], cmocka_dep, m_dep, sim_geometry_dep])
      test(suite_name + '_' + variant, exe, suite : ['core', variant], timeout : 300)
    endforeach
  endforeach
  # Experiment 1 end to end on the toy world (one seed: exp1_rig.c, compiled per
  # scalar build); metrics from tools/common/exp1_metrics.
  if get_option('tools')
    exp1_rig_sources = files('exp1_rig.c', 'toy_walk.c')
    foreach variant : ['fixed', 'float']
      exe = executable('test_experiment1_synthetic_' + variant, 'test_experiment1_synthetic.c', exp1_rig_sources,
        link_with : toyworld_exp1,
        dependencies : [idra_dep[variant], cmocka_dep, m_dep, sim_geometry_dep, host_common_dep])
      test('experiment1_synthetic_' + variant, exe, suite : ['core', variant], timeout : 600)
    endforeach
    # The same on every variant scene of config/scenes/variants (scene library),
    # for the tools' scalar build: one test per split, so that meson runs them in
    # parallel. Suite toy_variants: left out of the sanitized run of scripts/test.sh. The
    # development split asserts nothing but sane metrics (its medians guide tuning): also in
    # suite toy_variants_dev, which scripts/test.sh leaves out (2 minutes of its native stage).
    variants_exe = executable('test_experiment1_variants', 'test_experiment1_variants.c', exp1_rig_sources,
      link_with : toyworld_exp1,
      dependencies : [idra_dep_selected, cmocka_dep, m_dep, scene_dep, host_common_dep])
    foreach split : ['development', 'held-out']
      test('experiment1_variants_' + split.underscorify(), variants_exe, args : [meson.project_source_root(), split],
        suite : ['core', get_option('scalar'), 'toy_variants'] + (split == 'development' ? ['toy_variants_dev'] : []),
        timeout : 600)
    endforeach
  endif
endif

# Host-side suites (tools/common and friends): built once, not per scalar.
if get_option('tests') == 'full' and get_option('tools')
  host_suites = {'ini_doc' : host_common_dep, 'atomic_file' : host_common_dep,
                 'exp1_metrics' : host_common_dep}
  foreach suite_name, suite_dep : host_suites
    exe = executable('test_' + suite_name, 'test_' + suite_name + '.c',
      dependencies : [suite_dep, cmocka_dep])
    test(suite_name, exe, suite : 'host')
  endforeach
endif

# Command-line tools, run as a user would (tools/ is built only with -Dtools=true).
if get_option('tools') and get_option('tests') == 'full'
  # Figures need Debian's python3-matplotlib (a PATH python, e.g. pyenv's, may lack it).
  pymod = import('python')
  plot_python = pymod.find_installation('/usr/bin/python3', modules : ['matplotlib'], required : false)
  if not plot_python.found()
    plot_python = pymod.find_installation('python3', modules : ['matplotlib'], required : false)
  endif

  # idra-ica-demo (Appendix B) for both scalar builds, and its Fig. B.1 plot.
  foreach variant : ['fixed', 'float']
    test('ica_demo_help_' + variant, ica_demo_exe[variant], args : ['--help'], suite : ['tools', variant])
    test('ica_demo_' + variant, ica_demo_exe[variant],
      args : ['--seed', '1', '--max-amari', variant == 'fixed' ? '0.05' : '0.02'], suite : ['tools', variant])
    test('ica_demo_deflation_' + variant, ica_demo_exe[variant],
      args : ['--seed', '2', '--method', 'deflation', '--max-amari', variant == 'fixed' ? '0.05' : '0.02'],
      suite : ['tools', variant])
  endforeach
  if plot_python.found()
    test('plot_fig_b1', plot_python,
      args : [files('../tools/plot/fig_b1.py'), '--run', ica_demo_exe[get_option('scalar')],
              '--out', meson.current_build_dir() / 'fig_b1.png'],
      suite : 'tools', timeout : 120)
  endif

  # idra-kmeans-sim (Appendix C.2) and its Fig. C.2 plot.
  sh = find_program('sh')
  tool_script = files('tool_kmeans_sim.sh')
  foreach mode : ['help', 'online', 'batch', 'bad-args']
    test('kmeans_sim_' + mode.underscorify(), sh, args : [tool_script, mode, kmeans_sim_exe], suite : 'tools')
  endforeach
  # idra-behavior-sim (Appendix D) and its Fig. D.1 plot.
  behavior_script = files('tool_behavior_sim.sh')
  foreach mode : ['help', 'session', 'args', 'bad-args']
    test('behavior_sim_' + mode.underscorify(), sh, args : [behavior_script, mode, behavior_sim_exe], suite : 'tools')
  endforeach
  if plot_python.found()
    test('behavior_sim_plot', sh, args : [behavior_script, 'plot', behavior_sim_exe, plot_python.full_path(),
      files('../tools/plot/behavior_sim.py')], suite : 'tools', timeout : 120)
  endif
  if plot_python.found()
    # The experiment-2 figures (Fig. 5.10-5.11, learning curve) on a small synthetic CSV.
    test('plot_exp2', plot_python, args : [files('plot_exp2_test.py'), files('../tools/plot/exp2.py')],
      suite : 'tools', timeout : 120)
  endif
  if plot_python.found()
    test('kmeans_sim_plot', sh, args : [tool_script, 'plot', kmeans_sim_exe, plot_python.full_path(),
      files('../tools/plot/kmeans_sim.py')], suite : 'tools', timeout : 120)
  endif
endif

# Experiment 2 without the simulator: the toy arm world and the exp-2 agent
# description are compiled per scalar build (they call libidra).
if get_option('tests') == 'full'
  exp2_sources = files('toyworld_exp2.c', 'exp2_agent.c')
  foreach suite_name : ['experiment2_synthetic', 'agent']
    foreach variant : ['fixed', 'float']
      exe = executable('test_' + suite_name + '_' + variant, 'test_' + suite_name + '.c', exp2_sources,
        dependencies : [idra_dep[variant], cmocka_dep, m_dep, sim_geometry_dep])
      # suite exp2_synthetic: left out of the sanitized run of scripts/test.sh
      suites = suite_name == 'experiment2_synthetic' ? ['core', variant, 'exp2_synthetic'] : ['core', variant]
      test(suite_name + '_' + variant, exe, suite : suites, timeout : 600)
    endforeach
  endforeach
endif
