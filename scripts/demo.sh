#!/usr/bin/env bash
# The main job of the README. Experiment 1 (new goals on the simulated NAO)
# replaces this once the daemon and simulator exist; until then it builds the
# core and shows what it already does: the measured accuracy of every
# fixed-point function against libm, and the Cortex-M4 footprint.
set -euo pipefail
cd "$(dirname "$0")/.."
. scripts/lib/common.sh

ensure_packages
meson_configure build
ninja -C build >/dev/null
echo "IDRA demo: experiment 1 is not built yet; showing the fixed-point core."
echo
echo "Fixed-point (Q16.16) accuracy against double-precision libm (1 LSB = 2^-16):"
./build/test/test_scalar_fixed 2>&1 | grep -E 'worst' | sed 's/^ */  /'
echo
echo "Bit-exact checksums of the fixed-point core:"
./build/test/bitexact | sed 's/^/  /'
echo
echo "Cortex-M4F footprint:"
scripts/cross-check.sh build-arm | sed 's/^/  /'
