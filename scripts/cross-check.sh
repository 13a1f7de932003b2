#!/usr/bin/env bash
# Cortex-M4F cross build of lib/ and its link check: an image that pulls in
# every object of each archive is linked with no startup files and no system
# stubs, and must not contain an allocator, stdio, abort/exit or any OS call.
# Prints text/data/bss of both archives. Usage: scripts/cross-check.sh [BUILDDIR]
set -euo pipefail
cd "$(dirname "$0")/.."
build=${1:-build-arm}
if [ ! -f "$build/build.ninja" ]; then
  meson setup "$build" --cross-file cross/arm-none-eabi.ini -Dtests=none -Dtools=false -Dbuildtype=minsize -Db_staticpic=false \
    ${WERROR:+-Dwerror=true} >/dev/null
fi
ninja -C "$build" >/dev/null

cpu=(-mcpu=cortex-m4 -mthumb -mfpu=fpv4-sp-d16 -mfloat-abi=hard)
forbidden='^(malloc|calloc|realloc|free|_malloc_r|_free_r|_calloc_r|_realloc_r|printf|fprintf|vfprintf|sprintf|snprintf|puts|putchar|fputs|fwrite|fread|fopen|fclose|abort|exit|_exit|atexit|open|close|read|write|lseek|fstat|stat|isatty|sbrk|_sbrk|_open|_close|_read|_write|_lseek|_fstat|_isatty|_kill|_getpid|kill|getpid|time|clock|gettimeofday|_gettimeofday|getenv|signal|raise|system)$'
# Links probe.c against the archive and prints the forbidden symbols the image contains.
forbidden_in_image() {
  local archive=$1 incdir=$2 probe=$3 image=$4 log
  log=$(mktemp)
  # libm/libc are offered for what the float build legitimately needs (expf,
  # memset). A forbidden call either links into the image or, needing a
  # system stub that is not there, fails the link: both are reported.
  if ! arm-none-eabi-gcc "${cpu[@]}" -Os -std=c11 -ffreestanding -Ilib/include -I"$incdir" \
    -nostdlib -nostartfiles -Wl,--gc-sections -Wl,-e,Reset_Handler -Wl,--no-warn-rwx-segments \
    "$probe" "$archive" -lm -lc -lgcc -o "$image" >"$log" 2>&1; then
    local undefined_refs
    undefined_refs=$(grep -o "undefined reference to \`[^']*'" "$log" | sort -u | tr '\n' ' ')
    # A probe that does not even compile is a failure of its own: show why.
    [ -n "$undefined_refs" ] || undefined_refs="(no undefined symbol) $(head -5 "$log" | tr '\n' ' ')"
    echo "link-failed: $undefined_refs"
    rm -f "$log"
    return
  fi
  rm -f "$log"
  arm-none-eabi-nm "$image" | awk '{print $NF}' | grep -E "$forbidden" | tr '\n' ' ' || true
}

# The check must be able to fail: an archive that calls malloc and printf is caught.
selftest=$(mktemp -d)
trap 'rm -rf "$selftest"' EXIT
printf '#include <stdio.h>\n#include <stdlib.h>\nvoid bad(void);\nvoid bad(void) { void *p = malloc(8); printf("%%p", p); free(p); }\n' >"$selftest/bad.c"
printf 'void bad(void);\nvoid Reset_Handler(void);\nvoid Reset_Handler(void) { bad(); for (;;) {} }\n' >"$selftest/probe.c"
arm-none-eabi-gcc "${cpu[@]}" -Os -c "$selftest/bad.c" -o "$selftest/bad.o"
arm-none-eabi-ar rcs "$selftest/libbad.a" "$selftest/bad.o"
caught=$(forbidden_in_image "$selftest/libbad.a" "$build/lib/fixed" "$selftest/probe.c" "$selftest/bad.elf")
if [ -z "$caught" ]; then
  echo "cross-check: self-test failed, an archive calling malloc was not caught"
  exit 1
fi

status=0
for variant in fixed float; do
  lib=libidra.a; [ "$variant" = float ] && lib=libidra_float.a
  bad=$(forbidden_in_image "$build/lib/$lib" "$build/lib/$variant" cross/link_probe.c "$build/link_probe_$variant.elf")
  if [ -n "$bad" ]; then
    echo "cross-check: $lib ($variant) pulls in forbidden symbols: $bad"
    status=1
  fi
  undefined=$(arm-none-eabi-nm -u "$build/lib/$lib" | awk 'NF==2 {print $2}' | sort -u | grep -v '^idra_' | tr '\n' ' ')
  read -r text data bss <<<"$(arm-none-eabi-size -t "$build/lib/$lib" | awk 'END {print $1, $2, $3}')"
  echo "cortex-m4 $variant: $lib text=$text data=$data bss=$bss; external symbols: ${undefined:-none}"
done
exit $status
