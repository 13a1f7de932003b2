# libFuzzer targets of the checked LCM decoders (-Dfuzz=true, clang only).
# scripts/test.sh builds them in their own directory and runs each for a
# fixed time from the seed corpus make_seeds writes.
if cc.get_id() != 'clang'
  error('-Dfuzz=true needs clang (CC=clang meson setup ...)')
endif
fuzz_args = ['-fsanitize=fuzzer,address,undefined', '-fno-sanitize-recover=all']
fuzz_targets = []
foreach t : ['motor_command', 'joint_command', 'scene_command', 'image', 'joint_state', 'sim_truth', 'status',
             'module_link', 'node_step', 'node_links']
  fuzz_targets += executable('fuzz_' + t, 'fuzz_msg.c',
    c_args : fuzz_args + ['-DFUZZ_TYPE=' + t],
    link_args : fuzz_args,
    dependencies : idra_msgs_dep)
endforeach
executable('make_seeds', 'make_seeds.c', dependencies : idra_msgs_dep)

# The saved-state loader: persist.c compiled into the target with the CRC
# check left out, so random blobs reach the bounds and value checks.
fuzz_persist = executable('fuzz_persist', 'fuzz_persist.c', '../../lib/src/persist.c',
  c_args : fuzz_args + ['-DIDRA_PERSIST_NO_CRC'],
  link_args : fuzz_args,
  dependencies : idra_dep_selected)
executable('make_persist_seeds', 'make_persist_seeds.c', dependencies : idra_dep_selected)
