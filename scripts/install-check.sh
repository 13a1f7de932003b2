#!/usr/bin/env bash
# Installs the library into a scratch prefix and builds a consumer with
# pkg-config alone, for both variants: what other firmware would do.
# Usage: scripts/install-check.sh BUILDDIR
set -euo pipefail
cd "$(dirname "$0")/.."
build=${1:-build}
dest=$(mktemp -d)
trap 'rm -rf "$dest"' EXIT
meson install -C "$build" --destdir "$dest" --quiet >/dev/null
prefix=$(meson introspect "$build" --buildoptions | python3 -c \
  'import json,sys; print(next(o["value"] for o in json.load(sys.stdin) if o["name"]=="prefix"))')
libdir=$(meson introspect "$build" --buildoptions | python3 -c \
  'import json,sys; print(next(o["value"] for o in json.load(sys.stdin) if o["name"]=="libdir"))')
export PKG_CONFIG_PATH="$dest$prefix/$libdir/pkgconfig"
export PKG_CONFIG_SYSROOT_DIR="$dest"
for pc in idra idra-float; do
  # shellcheck disable=SC2046
  cc -std=c11 -Wall -Werror test/consumer/consumer.c $(pkg-config --cflags --libs "$pc") -o "$dest/consumer-$pc"
  "$dest/consumer-$pc"
done
