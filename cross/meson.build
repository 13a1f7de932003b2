# Bare-metal Cortex-M4 images run under qemu-system-arm (board/: reset and
# vector table, semihosting, newlib's system calls on it, the SysTick
# instruction counter, one linker script per machine). A test links
# board_dep[machine] and runs as qemu_system_arm with board_qemu[machine] +
# ['-semihosting-config', board_semihosting (+ ',arg=argv0,arg=argv1...'),
# '-kernel', its image].
qemu_system_arm = find_program('qemu-system-arm')

# Machine: its processor clock (SysTick's, in QEMU 7.2) in Hz.
board_machines = {'mps2-an386' : 25000000, 'netduinoplus2' : 168000000}
board_dir = meson.current_source_dir() / 'board'
board_dep = {}
board_qemu = {}
# Layouts linked but not run: the real STM32F405 (QEMU has no CCM), 168 MHz.
board_layouts = board_machines + {'stm32f405' : 168000000}
foreach machine, hz : board_layouts
  board_dep += {machine : declare_dependency(
    sources : files('board/startup.c', 'board/semihost.c', 'board/syscalls.c', 'board/icount.c',
               'board/stack_paint.c'),
    include_directories : include_directories('board'),
    compile_args : '-DBOARD_CPU_HZ=@0@u'.format(hz),
    link_args : ['-nostartfiles', '--specs=nano.specs', '-L' + board_dir, '-T' + machine + '.ld',
                 '-Wl,--gc-sections', '-Wl,--print-memory-usage', '-Wl,--no-warn-rwx-segments'])}
  if not board_machines.has_key(machine)
    continue
  endif
  # -icount shift=0: one instruction per virtual nanosecond (board/icount.h).
  board_qemu += {machine : ['-M', machine, '-nographic', '-monitor', 'none', '-serial', 'none',
                            '-icount', 'shift=0']}
endforeach
board_semihosting = 'enable=on,target=native'

test('board_exit_status', qemu_system_arm, suite : 'core', should_fail : true,
  args : board_qemu['mps2-an386'] + ['-semihosting-config', board_semihosting, '-kernel', executable('exit_status', 'exit_status.c', name_suffix : 'elf',
                                                dependencies : board_dep['mps2-an386'])])

# M4 instructions per call of the hot kernels (deterministic under -icount):
# meson test -C build-m4 --benchmark --verbose
benchmark('kernel_budget', qemu_system_arm, timeout : 120,
  args : board_qemu['mps2-an386'] + ['-semihosting-config', board_semihosting, '-kernel',
    executable('kernel_budget', 'kernel_budget.c', '../test/replay_world.c', name_suffix : 'elf',
      include_directories : include_directories('../test'),
      dependencies : [idra_dep['fixed'], board_dep['mps2-an386']])])
