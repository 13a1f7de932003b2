#!/usr/bin/env bash
# The longer board check (issue 18): the experiment-1 (gray and spectrum
# feeds) and experiment-2 agents replayed through the library alone for STEPS
# frames (default 3000) on x86-64, on aarch64 under qemu-user and on the
# emulated Cortex-M4 (mps2-an386; experiment 1 also with its frames in the
# camera's RGB565 buffers, --rgb565, there and on netduinoplus2 in the
# STM32F405's memory layout, its state in flash), from the states the
# native build trained; fails unless
# the command-stream and signal checksums agree, and prints the M4's
# instructions per step of each stage. Then the same agents (experiment 1's)
# open loop on the camera frames of a recorded experiment-1 log, and the
# experiment-2 agent on the camera frames and arm joints of a recorded
# experiment-2 session, when the native build has them.
# scripts/test.sh runs the short version (300 frames, pinned checksums).
# Usage: scripts/board-check.sh [STEPS]; build folders NATIVE (build),
# AARCH64 (build-aarch64), M4 (build-m4), configured here if missing.
set -euo pipefail
cd "$(dirname "$0")/.."
. scripts/lib/common.sh
steps=${1:-3000}
native=${NATIVE:-build} aarch64=${AARCH64:-build-aarch64} m4=${M4:-build-m4}
states="$PWD/$native/test"

[ -f "$native/build.ninja" ] || meson_configure "$native" -Dtests=bitexact -Dtools=false
ninja -C "$native" test/agent_replay test/exp1_state.bin test/exp1s_state.bin test/exp2_state.bin >/dev/null
[ -f "$aarch64/build.ninja" ] || meson_configure "$aarch64" --cross-file cross/aarch64-linux-gnu.ini -Dtests=bitexact \
  -Dtools=false -Dreplay_states="$states"
ninja -C "$aarch64" test/agent_replay >/dev/null
[ -f "$m4/build.ninja" ] || meson_configure "$m4" --cross-file cross/arm-none-eabi.ini -Dtests=bitexact -Dtools=false \
  -Dbuildtype=release -Db_staticpic=false -Dreplay_states="$states"
ninja -C "$m4" test/agent_replay.elf test/agent_replay_netduinoplus2.elf test/agent_replay_stm32f405.elf >/dev/null

out=$(mktemp -d)
trap 'rm -rf "$out"' EXIT
status=0
# compare AGENT OPTION...: AGENT run STATE OPTION... on every platform (exp1
# with --rgb565 also on netduinoplus2, the state in flash), the JSON lines
# compared.
compare() {
  local agent=$1; shift
  local run=("$agent" run "$states/${agent}_state.bin" "$@")
  "$native/test/agent_replay" "${run[@]}" >"$out/x86-64.json"
  qemu-aarch64 -L /usr/aarch64-linux-gnu "$aarch64/test/agent_replay" "${run[@]}" >"$out/aarch64.json"
  qemu-system-arm -M mps2-an386 -nographic -monitor none -serial none -icount shift=0 \
    -semihosting-config "enable=on,target=native,arg=agent_replay$(printf ',arg=%s' "${run[@]}")" \
    -kernel "$m4/test/agent_replay.elf" >"$out/cortex-m4.json"
  rm -f "$out/netduinoplus2.json"
  if [ "$agent" = exp1 ] && [[ " $* " == *" --rgb565 "* ]]; then
    qemu-system-arm -M netduinoplus2 -nographic -monitor none -serial none -icount shift=0 \
      -semihosting-config "enable=on,target=native,arg=agent_replay,arg=exp1,arg=run,arg=flash$(printf ',arg=%s' "$@")" \
      -kernel "$m4/test/agent_replay_netduinoplus2.elf" >"$out/netduinoplus2.json"
  fi
  python3 scripts/lib/replay_compare.py "$out"/*.json || status=1
}
for agent in exp1 exp1s exp2; do compare "$agent" --steps "$steps"; done
compare exp1 --rgb565 --steps "$steps"
# The recorded experiment-1 log's frames (a native build with the simulator
# writes them, test/meson.build), open loop, every frame of the file.
frames=$states/exp1_log_frames.bin
if [ -f "$frames" ]; then
  for agent in exp1 exp1s; do compare "$agent" --frames "$frames"; done
  compare exp1 --rgb565 --frames "$frames"
else
  echo "board-check: no $frames (a native build with -Dtools=true -Dsim=true records it): log replay skipped"
fi
frames=$states/exp2_log_frames.bin joints=$states/exp2_log_joints.bin
if [ -f "$frames" ] && [ -f "$joints" ]; then
  compare exp2 --frames "$frames" --joints "$joints"
else
  echo "board-check: no $frames or $joints (a native build with -Dtools=true -Dsim=true records them): exp2 log replay skipped"
fi
exit $status
