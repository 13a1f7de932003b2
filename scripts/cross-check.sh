#!/usr/bin/env bash
# Cortex-M4F cross build of lib/ and its link check: an image that pulls in
# every object of each archive is linked with no startup files and no system
# stubs, and must not contain an allocator, stdio, abort/exit or any OS call.
# Prints text/data/bss of both archives. Usage: scripts/cross-check.sh [BUILDDIR]
set -euo pipefail
cd "$(dirname "$0")/.."
build=${1:-build-arm}
if [ ! -f "$build/build.ninja" ]; then
  meson setup "$build" --cross-file cross/arm-none-eabi.ini -Dtests=none -Dtools=false -Dbuildtype=minsize \
    ${WERROR:+-Dwerror=true} >/dev/null
fi
ninja -C "$build" >/dev/null

cpu=(-mcpu=cortex-m4 -mthumb -mfpu=fpv4-sp-d16 -mfloat-abi=hard)
forbidden='^(malloc|calloc|realloc|free|_malloc_r|_free_r|_calloc_r|_realloc_r|printf|fprintf|vfprintf|sprintf|snprintf|puts|putchar|fputs|fwrite|fread|fopen|fclose|abort|exit|_exit|atexit|open|close|read|write|lseek|fstat|stat|isatty|sbrk|_sbrk|_open|_close|_read|_write|_lseek|_fstat|_isatty|_kill|_getpid|kill|getpid|time|clock|gettimeofday|_gettimeofday|getenv|signal|raise|system)$'
status=0
for variant in fixed float; do
  lib=libidra.a; [ "$variant" = float ] && lib=libidra_float.a
  inc="$build/lib/$variant"
  image="$build/link_probe_$variant.elf"
  # libm/libc are offered for what the float build legitimately needs (expf,
  # memset); anything they would drag in shows up in the symbol check below.
  arm-none-eabi-gcc "${cpu[@]}" -Os -std=c11 -ffreestanding -Ilib/include -I"$inc" \
    -nostdlib -nostartfiles -Wl,--gc-sections -Wl,-e,Reset_Handler -Wl,--no-warn-rwx-segments \
    cross/link_probe.c "$build/lib/$lib" -lm -lc -lgcc -o "$image"
  bad=$(arm-none-eabi-nm "$image" | awk '{print $NF}' | grep -E "$forbidden" || true)
  undefined=$(arm-none-eabi-nm -u "$build/lib/$lib" | awk 'NF==2 {print $2}' | sort -u | grep -v '^idra_' | tr '\n' ' ')
  if [ -n "$bad" ]; then
    echo "cross-check: $lib ($variant) pulls in forbidden symbols: $bad"
    status=1
  fi
  read -r text data bss <<<"$(arm-none-eabi-size -t "$build/lib/$lib" | awk 'END {print $1, $2, $3}')"
  echo "cortex-m4 $variant: $lib text=$text data=$data bss=$bss; external symbols: ${undefined:-none}"
done
exit $status
