#!/usr/bin/env bash
# idra-view on a short experiment-1 log (scripts/experiment.sh exp1 --fast
# --short, seed 0, camera logged):
#   headless: a frame every 100 steps and a video; the frame of step 600 has
#     the gaze marker of the wall panel at the pixel the logged gaze maps to
#     (seed0_steps.csv, the layout constants of view_compose.hpp);
#   window (with "window"): under Xvfb the paused window at step 600,
#     dumped with xwd, equals the headless frame of that step pixel for pixel,
#     and so do the pictures after the keys n (one step) and + (speed x2);
#   live (with "live"): in a private network namespace, idra-sim and
#     idra-core (300 steps from the post-training state) over udpm and
#     idra-view --headless on the same group write the frames of the session.
# usage: view_test.sh BUILD SRC [headless|window|live]
set -u
if [ "${3:-}" = live ] && [ "${IDRA_NETNS:-}" != 1 ]; then
  exec env IDRA_NETNS=1 unshare -rn bash "$0" "$@"
fi
build=$(cd "$1" && pwd) src=$(cd "$2" && pwd) what=${3:-headless}
view=$build/tools/idra-view/idra-view
tmp=$(mktemp -d); trap 'kill $(jobs -p) 2>/dev/null; rm -rf "$tmp"' EXIT
cd "$src"
py=/usr/bin/python3; [ -x $py ] || py=python3
fail=0
ok() { echo "ok: $*"; }
bad() { echo "FAIL: $*"; fail=1; }
cfg=(--robot config/robots/nao_sim.ini --net config/nets/exp1.ini)
scripts/experiment.sh exp1 --fast --short --seed 0 --no-figures --build "$(realpath --relative-to="$src" "$build")" \
  --out "$tmp/e" > "$tmp/e.txt" 2>&1 || { cat "$tmp/e.txt"; exit 1; }
log=$tmp/e/seed0/run.lcmlog at=600

"$view" --log "$log" "${cfg[@]}" --headless --out "$tmp/at" --at $at --paused > "$tmp/o" 2>&1 || { bad "headless --at"; cat "$tmp/o"; }
frame=$tmp/at/frame_$(printf %06d $at).png
if [ "$what" = headless ]; then
  "$view" --log "$log" "${cfg[@]}" --headless --out "$tmp/all" --video "$tmp/all.avi" > "$tmp/o" 2>&1
  rc=$? n=$(ls "$tmp/all" | wc -l)
  [ $rc -eq 0 ] && [ "$n" -eq 12 ] && [ -s "$tmp/all.avi" ] && ok "headless: $n frames (1,200 steps, every 100) and a video" ||
    { bad "headless frames (rc $rc, $n frames)"; cat "$tmp/o"; }
  "$py" - "$frame" "$tmp/e/seed0_steps.csv" $at tools/idra-view/view_compose.hpp <<'PY' > "$tmp/check" 2>&1
import csv, re, sys
import matplotlib.image as mpimg
frame, steps, at, header = sys.argv[1], sys.argv[2], int(sys.argv[3]), open(sys.argv[4]).read()
rect = [int(v) for v in re.search(r"kWallRect\((\d+), (\d+), (\d+), (\d+)\)", header).groups()]
x_max, y_min, y_max = (float(v) for v in re.search(r"kWallX = ([-\d.]+), kWallYMin = ([-\d.]+), kWallYMax = ([-\d.]+);", header).groups())
b, g, r = (int(v) for v in re.search(r"kGazeColour\((\d+), (\d+), (\d+)\)", header).groups())
row = next(r for r in csv.DictReader(open(steps)) if int(r["seq"]) == at)
gx, gy = float(row["gaze_x"]), float(row["gaze_y"])
assert -x_max < gx < x_max and y_min < gy < y_max, f"gaze {gx} {gy} outside the panel"
px = rect[0] + round((gx + x_max) / (2 * x_max) * (rect[2] - 1))
py = rect[1] + round((y_max - gy) / (y_max - y_min) * (rect[3] - 1))
img = (mpimg.imread(frame)[..., :3] * 255 + 0.5).astype(int)
got = img[py, px]
assert abs(got[0] - r) <= 8 and abs(got[1] - g) <= 8 and abs(got[2] - b) <= 8, f"pixel ({px}, {py}) is {got}, not the marker {r, g, b}"
print(f"gaze ({gx:.3f}, {gy:.3f}) m at step {at} is marked at pixel ({px}, {py})")
PY
  [ $? -eq 0 ] && ok "$(cat "$tmp/check")" || { bad "gaze marker"; cat "$tmp/check"; }
  exit $fail
fi

if [ "$what" = live ]; then
  ip link set lo up && ip route add 224.0.0.0/4 dev lo || { echo "no multicast route in the namespace"; exit 1; }
  url='udpm://239.255.76.67:7667?ttl=0'
  # a bigger socket buffer: the viewer is one more reader of every camera frame on a busy machine
  "$view" --lcm-url "$url&recv_buf_size=4194304" "${cfg[@]}" --headless --out "$tmp/live" --every 50 > "$tmp/view.txt" 2>&1 & vpid=$!
  for _ in $(seq 1 100); do grep -q 'watching' "$tmp/view.txt" && break; sleep 0.1; done
  cp -r "$tmp/e/seed0/trained" "$tmp/st"
  "$build/sim/idra-sim" --scene "$tmp/e/scene_run.ini" --lockstep --session 9 --steps 301 --lcm-url "$url" > /dev/null 2>&1 & simpid=$!
  "$build/tools/idra-core/idra-core" "${cfg[@]}" --seed 0 --set module:im1.train_samples=500 --state "$tmp/st" --mode run \
    --steps 300 --lcm-url "$url" > "$tmp/core.txt" 2>&1
  rc=$?; sleep 0.5; kill $simpid 2>/dev/null; kill -TERM $vpid; wait $vpid; vrc=$?
  n=$(ls "$tmp/live" 2>/dev/null | wc -l)
  [ $rc -eq 0 ] && [ $vrc -eq 0 ] && [ "$n" -ge 4 ] && ok "live over udpm: $(tail -1 "$tmp/view.txt")" ||
    { bad "live viewer (core $rc, viewer $vrc, $n frames)"; cat "$tmp/view.txt"; tail -2 "$tmp/core.txt"; }
  exit $fail
fi

# window: Xvfb with a screen larger than the window
command -v Xvfb > /dev/null && command -v xwd > /dev/null && command -v xdotool > /dev/null ||
  { echo "FAIL: Xvfb, xwd or xdotool missing (xvfb, x11-apps, xdotool)"; exit 1; }
for d in $(seq 90 120); do [ -e /tmp/.X11-unix/X$d ] || [ -e /tmp/.X$d-lock ] || break; done
Xvfb :$d -screen 0 1400x900x24 -nolisten tcp > "$tmp/xvfb.txt" 2>&1 & xpid=$!
export DISPLAY=:$d XDG_RUNTIME_DIR=$tmp
"$view" --log "$log" "${cfg[@]}" --at $at --paused > "$tmp/win.txt" 2>&1 & vpid=$!
shot=""
for _ in $(seq 1 100); do # the window exists once xwd finds it; then give it time to paint
  if xwd -name idra-view -silent -out "$tmp/shot.xwd" 2> /dev/null; then sleep 1.5; xwd -name idra-view -silent -out "$tmp/shot.xwd" && shot=1; break; fi
  sleep 0.2
done
[ -n "$shot" ] || { bad "no idra-view window under Xvfb"; cat "$tmp/win.txt" "$tmp/xvfb.txt"; exit 1; }
"$py" test/view/screenshot_matches.py "$tmp/shot.xwd" "$frame" > "$tmp/cmp" 2>&1 &&
  ok "the paused window at step $at equals its headless frame ($(cat "$tmp/cmp"))" || { bad "window and frame differ"; cat "$tmp/cmp"; }
# keys (xdotool: the pointer over the window gives it the keyboard, no window manager here): n steps once,
# + doubles the speed; each picture equals the headless frame of that step and speed
xdotool mousemove 600 400
for k in "n:$((at + 1)):1" "plus n:$((at + 2)):2"; do
  IFS=: read -r keys step speed <<< "$k"
  xdotool key $keys && sleep 1 && xwd -name idra-view -silent -out "$tmp/key.xwd" || { bad "keys '$keys'"; continue; }
  "$view" --log "$log" "${cfg[@]}" --headless --out "$tmp/k" --at $step --paused --speed $speed > /dev/null 2>&1
  "$py" test/view/screenshot_matches.py "$tmp/key.xwd" "$tmp/k/frame_$(printf %06d $step).png" > "$tmp/cmp" 2>&1 &&
    ok "keys '$keys': the window shows step $step at ${speed}x, as the headless frame" || { bad "keys '$keys'"; cat "$tmp/cmp"; }
done
kill $vpid $xpid 2>/dev/null; wait $vpid $xpid 2>/dev/null
exit $fail
