#!/bin/sh
# idra-sim's command line: every kind of bad scene file is refused with
# file:line: key, exit status 2 and nothing started; bad LCM URLs too.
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
expect unknown_key "${ok}colour = 1 2 3\n" "$dir/unknown_key.ini:3: colour: unknown key"
expect unknown_section "${ok}[boards A]\nsize = 1 1\n" "$dir/unknown_section.ini:3: boards A: unknown section"
expect bad_colour "${ok}background = 300 0 0\n" "$dir/bad_colour.ini:3: background: '300 0 0' is not R G B"
expect missing_key "[scene]\ncamera_width = 160\n" "$dir/missing_key.ini:1: wall_distance: missing"
expect bad_number "${ok}camera_width = 16o\n" "$dir/bad_number.ini:3: camera_width:"
expect duplicate "${ok}wall_distance = 2\n" "$dir/duplicate.ini:3: wall_distance: given twice"
expect bad_kind "${ok}[board A]\nsize = 2 2\n[shape A]\nkind = pentagon\ncentre = 0 0\nsize = 0.2\n" "$dir/bad_kind.ini:6: kind: 'pentagon' is not a shape"
expect shape_no_board "${ok}[shape Z]\nkind = star\n" "$dir/shape_no_board.ini:3: [shape]: board 'Z' is not defined above"
expect shape_outside "${ok}[board A]\nsize = 1 1\n[shape A]\nkind = star\ncentre = 0.45 0\nsize = 0.2\n" "$dir/shape_outside.ini:5: centre: shape 1 of board 'A' reaches beyond the board"
expect shape_missing "${ok}[board A]\nsize = 1 1\n[shape A]\nkind = star\n" "$dir/shape_missing.ini:5: centre: missing"
expect phase_order "${ok}[board A]\nsize = 1 1\n[phase]\nfrom_step = 0\nboard = A\n[phase]\nfrom_step = 0\nboard = A\n" "$dir/phase_order.ini:8: from_step: phases must start at increasing steps"
expect phase_board "${ok}[phase]\nfrom_step = 0\nboard = Q\n" "$dir/phase_board.ini:3: board: board 'Q' is not defined"
expect phase_first "${ok}[phase]\nfrom_step = 5\nboard = none\n" "$dir/phase_first.ini:3: from_step: the first phase must start at step 0"
expect head_limit "${ok}head = 0 1.0\n" "$dir/head_limit.ini:3: head: HeadPitch 1 is outside"
expect bad_bool "${ok}head_fixed = maybe\n" "$dir/bad_bool.ini:3: head_fixed:"
expect image_missing "${ok}[board A]\nsize = 1 1\nimage = nothere.png\n" "$dir/image_missing.ini:5: image: cannot read image"
expect syntax "${ok}this line has no equals sign\n" "$dir/syntax.ini:3: syntax:"
expect outside_section "wall_distance = 1\n[scene]\nwall_distance = 1\n" "$dir/outside_section.ini:1: wall_distance: key outside any section"
long=$(printf 'x%.0s' $(seq 1 300))
expect long_line "${ok}; ${long}\n" "$dir/long_line.ini:3: line: longer than"
expect no_scene "[ball]\nradius = 0.04\n" "$dir/no_scene.ini:1: [scene]: missing"
# Several errors: all reported, one line each.
printf '[scene]\nwall_distance = -1\nbackground = x\nfoo = 1\n' >"$dir/many.ini"
n=$("$sim" --scene "$dir/many.ini" --lcm-url memq:// 2>&1 | grep -c "$dir/many.ini:")
[ "$n" -eq 3 ] || { echo "FAIL many: $n error lines, wanted 3"; fail=1; }
"$sim" --scene "$dir/none.ini" >/dev/null 2>&1; [ $? -eq 2 ] || { echo "FAIL missing file"; fail=1; }
# LCM URLs: typos and ttl > 0 are refused before anything starts.
for url in "udpm://239.255.76.67:7667?tll=0" "udpm://239.255.76.67:7667?ttl=1" "tcpq://localhost:7700" "udpm://8.8.8.8:7667"; do
  out=$("$sim" --scene "$scenes/exp1.ini" --lcm-url "$url" --steps 1 2>&1); rc=$?
  [ $rc -eq 2 ] || { echo "FAIL url $url: exit $rc: $out"; fail=1; }
done
"$sim" --scene "$scenes/exp1.ini" --bogus >/dev/null 2>&1; [ $? -eq 2 ] || { echo "FAIL unknown option"; fail=1; }
"$sim" --help | grep -q -- "--lcm-url" || { echo "FAIL --help"; fail=1; }
for f in "$scenes"/*.ini; do
  "$sim" --scene "$f" --check || { echo "FAIL $f does not load"; fail=1; }
done
[ $fail -eq 0 ] && echo "cli: all cases refused as expected"
exit $fail
