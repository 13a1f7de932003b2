#!/usr/bin/env bash
# The test command of the README. On a fresh Debian 12 / Ubuntu machine it
# installs what is missing, then runs, stopping at the first failure:
#   1. the native build: every core suite against both scalar builds;
#   2. an install of the library used by a consumer through pkg-config;
#   3. the same suites under AddressSanitizer + UndefinedBehaviorSanitizer;
#   4. the Cortex-M4F cross build and its no-malloc/no-stdio/no-OS link check;
#   5. the bit-exactness checksums and the replays of the experiment-1 and -2
#      agents (command-stream checksums) built for aarch64 and run under
#      qemu-user, and for the Cortex-M4 and run on emulated boards
#      (qemu-system-arm: mps2-an386, and netduinoplus2 in the STM32F405's
#      memory layout, whose link for the real part must fit too), among them the
#      experiment-1 agents on the camera frames of an experiment-1 log and
#      the experiment-2 agent on the frames and arm joints of an
#      experiment-2 session the native build recorded, compared with the
#      native replay's checksums;
#   6. the libFuzzer targets of the LCM decoders (clang), each for a fixed
#      time (FUZZ_SECONDS, default 20 s for what idra-sim receives, half that
#      for the other types).
# Quiet on success apart from a summary; logs are kept in build*/meson-logs.
set -euo pipefail
cd "$(dirname "$0")/.."
. scripts/lib/common.sh

ensure_packages
werror=()
[ "${CI:-}" = "true" ] && werror=(-Dwerror=true) && export WERROR=1

passed=0
failed=0
started=$(date +%s)
# Runs meson test in DIR, adds its counts to the totals, shows the log on failure.
run_suite() {
  local dir=$1 label=$2; shift 2
  local out; out=$(mktemp)
  local t0; t0=$(date +%s)
  meson test -C "$dir" --num-processes 2 --print-errorlogs "$@" >"$out" 2>&1 &
  local pid=$!
  # on a terminal: the last test finished and the time so far, redrawn
  if [ -t 1 ]; then
    while kill -0 $pid 2>/dev/null; do
      printf '\r\033[K  %s: %s (%s)' "$label" "$(grep -E '^ *[0-9]+/[0-9]+ ' "$out" | tail -1 | awk '{print $1, $2, $3, $4}')" "$(elapsed $t0)"
      sleep 1
    done
    printf '\r\033[K'
  fi
  if wait $pid; then
    local ok; ok=$(awk '/^Ok:/ {print $2}' "$out")
    passed=$((passed + ${ok:-0}))
    echo "  $label: ${ok:-0} tests ok in $(elapsed $t0)"
    rm -f "$out"
  else
    cat "$out"
    local ok bad; ok=$(awk '/^Ok:/ {print $2}' "$out"); bad=$(awk '/^Fail:/ {print $2}' "$out")
    passed=$((passed + ${ok:-0})); failed=$((failed + ${bad:-1}))
    rm -f "$out"
    echo "$label: FAILED"
    echo "test.sh: $passed passed, $failed failed in $(elapsed $started)"
    exit 1
  fi
}

# build DIR [TARGET...]: ninja, quiet unless it fails (then its output and the totals, and stop)
build() {
  local dir=$1 log
  shift
  log=$(mktemp)
  if ! ninja -C "$dir" "$@" >"$log" 2>&1; then
    tail -40 "$log"
    rm -f "$log"
    echo "$dir: build FAILED"
    echo "test.sh: $passed passed, $((failed + 1)) failed in $(elapsed $started)"
    exit 1
  fi
  rm -f "$log"
}

echo "native build (fixed and float)"
meson_configure build "${werror[@]}"
build build
# the toy world's development split only guides tuning (it asserts sane metrics, no target): run it
# with meson test -C build --suite toy_variants
run_suite build "native" --no-suite toy_variants_dev

echo "installed library, consumed through pkg-config ($(elapsed $started) so far)"
scripts/install-check.sh build | sed 's/^/  /'
passed=$((passed + 1))

echo "sanitizers (address, undefined) ($(elapsed $started) so far)"
meson_configure build-san "${werror[@]}" -Dbuildtype=debug -Db_sanitize=address,undefined \
  -Db_lundef=false -Dc_args=-fno-sanitize-recover=all
build build-san
# The synthetic experiment 1 and the 10,000-flip persistence check are 10-20x slower
# here: one seed and 1,000 flips (the native run does all of them).
# experiment2_short (suite exp2_e2e: 70 s natively, ICA training 10-20x slower here) and the
# synthetic experiment 2 (suite exp2_synthetic: even with IDRA_EXP2_SEEDS=1 IDRA_EXP2_RUN=1000
# its three ICA trainings take 140 s here; test_agent runs the same agent) and variants_short (suite
# variants_e2e: 57 s here, the same paths as experiment1_short and experiment_files) and the toy-world
# variant suite (suite toy_variants: 105 seeds of the synthetic experiment 1, whose rig the one
# seed above runs) and the placed-net tests (suite dist_e2e: separate idra-core processes replaying
# both experiments, the nodes' code is the daemon's that the sanitized daemon tests run) run natively only.
# (No comment line inside the command below: it would end the command after the variables.)
IDRA_EXP1_SEEDS=1 IDRA_PERSIST_FLIPS=1000 \
ASAN_OPTIONS=detect_leaks=1:abort_on_error=1 UBSAN_OPTIONS=print_stacktrace=1:halt_on_error=1 \
  run_suite build-san "sanitized" --no-suite exp2_e2e --no-suite exp2_synthetic --no-suite variants_e2e \
  --no-suite toy_variants --no-suite x11 --no-suite dist_e2e

echo "cortex-m4 cross build ($(elapsed $started) so far)"
scripts/cross-check.sh build-arm | sed 's/^/  /'
passed=$((passed + 1))

echo "aarch64 bit-exactness under qemu-user ($(elapsed $started) so far)"
# replay_states: the agents' states the native build trained (test/agent_replay.c), and the
# inputs of the experiment-1 and -2 logs it recorded with the native replay's checksums (test/meson.build).
meson_configure build-aarch64 --cross-file cross/aarch64-linux-gnu.ini -Dtests=bitexact -Dtools=false \
  -Dreplay_states="$PWD/build/test" "${werror[@]}"
build build-aarch64
run_suite build-aarch64 "aarch64"

echo "cortex-m4 on an emulated board (qemu-system-arm, cross/board) ($(elapsed $started) so far)"
meson_configure build-m4 --cross-file cross/arm-none-eabi.ini -Dtests=bitexact -Dtools=false -Dbuildtype=release \
  -Db_staticpic=false -Dreplay_states="$PWD/build/test" "${werror[@]}"
build build-m4
run_suite build-m4 "cortex-m4"

echo "fuzzing the LCM decoders (clang, address, undefined) ($(elapsed $started) so far)"
CC=clang meson_configure build-fuzz -Dfuzz=true -Dsim=false -Db_lundef=false -Db_sanitize=address,undefined \
  -Dc_args=-fsanitize=fuzzer-no-link "${werror[@]}"
fuzz_types="motor_command joint_command scene_command image joint_state sim_truth status module_link node_step node_links"
build build-fuzz test/fuzz/make_seeds $(for t in $fuzz_types; do echo test/fuzz/fuzz_$t; done)
corpus=build-fuzz/corpus
build-fuzz/test/fuzz/make_seeds "$corpus"
# Runs one libFuzzer target for SECONDS over its corpus folder; a crash stops the script.
run_fuzzer() {
  local name=$1 secs=$2 dir=$3 log=build-fuzz/$1.log
  if ASAN_OPTIONS=detect_leaks=1:abort_on_error=1 UBSAN_OPTIONS=print_stacktrace=1:halt_on_error=1 \
      "build-fuzz/test/fuzz/$name" -max_total_time="$secs" -rss_limit_mb=2048 -print_final_stats=1 \
      "$dir" >"$log" 2>&1; then
    echo "  $name: $(awk '/stat::number_of_executed_units/ {print $2}' "$log") inputs in ${secs} s, clean"
    passed=$((passed + 1))
  else
    tail -40 "$log"
    failed=$((failed + 1))
    echo "$name: FAILED (log: $log)"
    echo "test.sh: $passed passed, $failed failed in $(elapsed $started)"
    exit 1
  fi
}

for t in $fuzz_types; do
  secs=${FUZZ_SECONDS:-20}
  case $t in motor_command|joint_command|scene_command) ;; *) secs=$(( (secs + 1) / 2 ));; esac
  run_fuzzer "fuzz_$t" "$secs" "$corpus/$t"
done

echo "fuzzing the saved-state loader (CRC compiled out, address, undefined) ($(elapsed $started) so far)"
build build-fuzz test/fuzz/fuzz_persist test/fuzz/make_persist_seeds
build-fuzz/test/fuzz/make_persist_seeds "$corpus/persist"
run_fuzzer fuzz_persist "${FUZZ_PERSIST_SECONDS:-30}" "$corpus/persist"

echo "test.sh: $passed passed, $failed failed in $(elapsed $started)"
