#!/usr/bin/env bash
# The project's types jar decodes every event of an experiment-1 log (what
# lcm-spy shows), and an event with a foreign fingerprint is reported.
# usage: java_decode_test.sh BUILD SRC JAR
set -u
build=$(cd "$1" && pwd) src=$(cd "$2" && pwd) jar=$3
tmp=$(mktemp -d); trap 'rm -rf "$tmp"' EXIT
cd "$src"
cp=/usr/share/java/lcm.jar:$jar
javac -nowarn -cp "$cp" -d "$tmp" test/core/DecodeLog.java || exit 1
scripts/experiment.sh exp1 --fast --short --seed 0 --no-figures --build "$(realpath --relative-to="$src" "$build")" \
  --out "$tmp/e" > "$tmp/e.txt" 2>&1 || { cat "$tmp/e.txt"; exit 1; }
log=$tmp/e/seed0/run.lcmlog fail=0
if java -cp "$cp:$tmp" DecodeLog "$jar" "$log" > "$tmp/o" 2>&1 && grep -q 'IDRA_STATUS status_t' "$tmp/o" &&
  grep -q 'IDRA_CAMERA image_t' "$tmp/o"; then
  echo "ok: the types jar decodes the log: $(tail -1 "$tmp/o")"
else
  echo "FAIL: decoding with the types jar"; cat "$tmp/o"; fail=1
fi
# one event of foreign bytes appended (LCM log framing: sync word, number, time, lengths, channel, data)
cp "$log" "$tmp/bad.lcmlog"
python3 -c 'import struct, sys
ch, data = b"IDRA_STATUS", bytes(range(40))
open(sys.argv[1], "ab").write(struct.pack(">IqqII", 0xEDA1DA01, 999999, 1, len(ch), len(data)) + ch + data)' "$tmp/bad.lcmlog"
if java -cp "$cp:$tmp" DecodeLog "$jar" "$tmp/bad.lcmlog" > "$tmp/o" 2>&1; then
  echo "FAIL: a foreign event went unnoticed"; fail=1
else
  echo "ok: a foreign event is reported: $(grep -m1 'unknown fingerprint' "$tmp/o")"
fi
exit $fail
