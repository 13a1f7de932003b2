# Shared helpers of the tool tests (sourced, POSIX sh). The caller sets
# tool=PATH and name=PROGRAM-NAME first; results are counted in $failures
# and tool_test_finish prints the verdict and sets the exit status.
tmp=$(mktemp -d) || exit 1
trap 'rm -rf "$tmp"' EXIT
failures=0

fail() { echo "$*"; failures=$((failures + 1)); }

# expect_line FILE TEXT: FILE holds a line equal to TEXT.
expect_line() {
  grep -Fxq -- "$2" "$1" || { echo "missing line: '$2' in:"; cat "$1"; failures=$((failures + 1)); }
}
# run_ok ARGS...: the tool exits 0; its stdout goes to $tmp/out.
run_ok() {
  "$tool" "$@" >"$tmp/out" 2>"$tmp/err"
  rc=$?
  [ $rc -eq 0 ] || { echo "exit $rc for: $*"; cat "$tmp/err"; failures=$((failures + 1)); }
}
# run_bad ARGS...: exit status 2, a message naming the program, nothing on stdout.
run_bad() {
  "$tool" "$@" >"$tmp/out" 2>"$tmp/err" </dev/null
  rc=$?
  [ $rc -eq 2 ] || fail "exit $rc (want 2) for: $*"
  grep -q "^$name: " "$tmp/err" || { echo "no message for: $*"; cat "$tmp/err"; failures=$((failures + 1)); }
  [ ! -s "$tmp/out" ] || fail "stdout not empty for: $*"
}
# expect_png FILE: FILE starts with the PNG signature.
expect_png() {
  head -c 8 "$1" | od -An -tx1 | grep -q '89 50 4e 47 0d 0a 1a 0a' || fail "no PNG written: $1"
}
# tool_test_finish MODE: prints "MODE: ok" or the failure count; exit status.
tool_test_finish() {
  [ $failures -eq 0 ] && echo "$1: ok" || echo "$1: $failures failure(s)"
  [ $failures -eq 0 ]
}
