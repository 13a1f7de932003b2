#!/bin/sh
# idra-sim's command line: every kind of bad scene file is refused with
# file:line: [section] key: what is wrong (tools/common's INI front end),
# exit status 2 and nothing started; bad LCM URLs too.
# Usage: cli_test.sh IDRA_SIM SCENE_DIR
set -u
sim=$1 scenes=$2
dir=$(mktemp -d)
trap 'rm -rf "$dir"' EXIT
fail=0
# expect NAME "file contents" "expected message fragment"
expect() {
  printf '%b' "$2" >"$dir/$1.ini"
  out=$("$sim" --scene "$dir/$1.ini" --lcm-url memq:// --steps 1 2>&1)
  rc=$?
  if [ $rc -ne 2 ] || ! printf '%s' "$out" | grep -qF "$3"; then
    echo "FAIL $1: exit $rc, output: $out (wanted '$3')"
    fail=1
  fi
}
ok='[scene]\nwall_distance = 1.5\n'
expect unknown_key "${ok}colour = 1 2 3\n" "$dir/unknown_key.ini:3: [scene] colour: unknown key"
expect unknown_section "${ok}[boards A]\nsize = 1 1\n" "$dir/unknown_section.ini:3: [boards A] unknown section"
expect bad_colour "${ok}background = 300 0 0\n" "$dir/bad_colour.ini:3: [scene] background: '300 0 0' is not R G B"
expect missing_key "[scene]\ncamera_width = 160\n" "$dir/missing_key.ini:1: [scene] wall_distance: missing"
expect bad_number "${ok}camera_width = 16o\n" "$dir/bad_number.ini:3: [scene] camera_width:"
expect duplicate "${ok}wall_distance = 2\n" "$dir/duplicate.ini:3: [scene] wall_distance: duplicate key"
expect bad_kind "${ok}[board A]\nsize = 2 2\n[shape A]\nkind = pentagon\ncentre = 0 0\nsize = 0.2\n" "$dir/bad_kind.ini:6: [shape A] kind: 'pentagon' is not a shape"
expect shape_no_board "${ok}[shape Z]\nkind = star\n" "$dir/shape_no_board.ini:3: [shape Z] board 'Z' is not defined above"
expect shape_outside "${ok}[board A]\nsize = 1 1\n[shape A]\nkind = star\ncentre = 0.45 0\nsize = 0.2\n" "$dir/shape_outside.ini:7: [shape A] centre: shape 1 of board 'A' reaches beyond the board"
expect shape_missing "${ok}[board A]\nsize = 1 1\n[shape A]\nkind = star\n" "$dir/shape_missing.ini:5: [shape A] centre: missing"
expect shape_unknown "${ok}[board A]\nsize = 1 1\n[shape A]\nkind = star\ncentre = 0 0\nsize = 0.1\n[shape A]\nkind = star\ncentre = 0 0\nsize = 0.1\nrotaton = 5\n" "$dir/shape_unknown.ini:13: [shape A] rotaton: unknown key"
expect phase_order "${ok}[board A]\nsize = 1 1\n[phase]\nfrom_step = 0\nboard = A\n[phase]\nfrom_step = 0\nboard = A\n" "$dir/phase_order.ini:9: [phase] from_step: phases must start at increasing steps"
expect phase_board "${ok}[phase]\nfrom_step = 0\nboard = Q\n" "$dir/phase_board.ini:5: [phase] board: board 'Q' is not defined"
expect phase_first "${ok}[phase]\nfrom_step = 5\nboard = none\n" "$dir/phase_first.ini:4: [phase] from_step: the first phase must start at step 0"
expect head_limit "${ok}head = 0 1.0\n" "$dir/head_limit.ini:3: [scene] head: HeadPitch 1 is outside"
expect bad_bool "${ok}head_fixed = maybe\n" "$dir/bad_bool.ini:3: [scene] head_fixed:"
expect image_missing "${ok}[board A]\nsize = 1 1\nimage = nothere.png\n" "$dir/image_missing.ini:5: [board A] image: cannot read image"
expect syntax "${ok}this line has no equals sign\n" "$dir/syntax.ini:3: expected key = value"
expect outside_section "wall_distance = 1\n[scene]\nwall_distance = 1\n" "$dir/outside_section.ini:1: wall_distance: key before any section"
long=$(printf 'x%.0s' $(seq 1 300))
expect long_line "${ok}; ${long}\n" "$dir/long_line.ini:3: line too long"
expect no_scene "[ball]\nradius = 0.04\n" "$dir/no_scene.ini: no [scene] section"
# Several errors: all reported, one line each (bad values, an unknown key, a
# bad key of a repeated section).
printf '[scene]\nwall_distance = -1\nbackground = x\nfoo = 1\n[phase]\nfrom_step = 0\nboard = none\nbord = x\n' >"$dir/many.ini"
n=$("$sim" --scene "$dir/many.ini" --lcm-url memq:// 2>&1 | grep -c "$dir/many.ini:")
[ "$n" -eq 4 ] || { echo "FAIL many: $n error lines, wanted 4"; fail=1; }
"$sim" --scene "$dir/none.ini" >/dev/null 2>&1; [ $? -eq 2 ] || { echo "FAIL missing file"; fail=1; }
# LCM URLs: typos and ttl > 0 are refused before anything starts.
for url in "udpm://239.255.76.67:7667?tll=0" "udpm://239.255.76.67:7667?ttl=1" "tcpq://localhost:7700" "udpm://8.8.8.8:7667"; do
  out=$("$sim" --scene "$scenes/exp1.ini" --lcm-url "$url" --steps 1 2>&1); rc=$?
  [ $rc -eq 2 ] || { echo "FAIL url $url: exit $rc: $out"; fail=1; }
done
"$sim" --scene "$scenes/exp1.ini" --bogus >/dev/null 2>&1; [ $? -eq 2 ] || { echo "FAIL unknown option"; fail=1; }
"$sim" --help | grep -q -- "--lcm-url" || { echo "FAIL --help"; fail=1; }
for f in "$scenes"/*.ini; do
  out=$("$sim" --scene "$f" --check 2>&1) && [ -z "$out" ] || { echo "FAIL $f does not load cleanly: $out"; fail=1; }
done
[ $fail -eq 0 ] && echo "cli: all cases refused as expected"
exit $fail
