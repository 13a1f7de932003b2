#!/bin/sh
# Runs idra-kmeans-sim the way a user would and checks what it prints.
# usage: tool_kmeans_sim.sh MODE TOOL [PYTHON PLOT_SCRIPT]
#   MODE: help | online | batch | bad-args | plot
set -u
mode=$1 tool=$2
name=idra-kmeans-sim
. "$(dirname "$0")/tool_test_lib.sh"

case $mode in
help)
  run_ok --help
  grep -q '^usage: idra-kmeans-sim ' "$tmp/out" || { echo "no usage line"; failures=$((failures + 1)); }
  for opt in --threshold --max-clusters --max-points --min-distance --metric --k --random --stdin --out; do
    grep -q -- "$opt" "$tmp/out" || { echo "--help does not mention $opt"; failures=$((failures + 1)); }
  done
  ;;
online)
  run_ok 0,0 0.1,0 1,1 1.1,1 0.5,0.5 --threshold 0.3 --max-clusters 2
  expect_line "$tmp/out" "point 0 (0, 0): founded cluster 0"
  expect_line "$tmp/out" "point 1 (0.1, 0): joined cluster 0"
  expect_line "$tmp/out" "point 4 (0.5, 0.5): assigned to cluster 0 (no room for a new cluster)"
  expect_line "$tmp/out" "clusters: 2"
  expect_line "$tmp/out" "   0       2  0.05, 0"
  expect_line "$tmp/out" "   1       2  1.05, 1"
  run_ok 0,0 0.25,0 0.125,0.125 --threshold 0.5 --max-points 2
  expect_line "$tmp/out" "point 2 (0.125, 0.125): assigned to cluster 0 (cluster full)"
  expect_line "$tmp/out" "   0       2  0.125, 0"
  run_ok 0,0 0.375,0 --threshold 0.3 --min-distance 0.5
  expect_line "$tmp/out" "point 1 (0.375, 0): assigned to cluster 0 (a centroid would come too close)"
  # RMS: 0.25 per coordinate is 0.25 in rms but 0.5 in euclidean distance.
  run_ok --dim 4 0,0,0,0 0.25,0.25,0.25,0.25 --metric rms --threshold 0.3
  expect_line "$tmp/out" "clusters: 1"
  printf '0 0\n# a comment\n\n1, 1\n  2\t2  \n' | "$tool" --stdin --threshold 0.5 >"$tmp/out" || failures=$((failures + 1))
  expect_line "$tmp/out" "point 2 (2, 2): founded cluster 2"
  # Seeded random points and CSV output: one row per point, one per cluster.
  run_ok --random 200 --seed 3 --threshold 0.25 --max-clusters 12 --quiet --out "$tmp/csv"
  [ "$(wc -l <"$tmp/csv/points.csv")" -eq 201 ] || { echo "points.csv rows"; failures=$((failures + 1)); }
  n=$(sed -n 's/^clusters: //p' "$tmp/out")
  [ "$(wc -l <"$tmp/csv/centroids.csv")" -eq $((n + 1)) ] || { echo "centroids.csv rows"; failures=$((failures + 1)); }
  head -1 "$tmp/csv/points.csv" | grep -qx 'x0,x1,assigned,outcome,cluster' || { echo "points.csv header"; failures=$((failures + 1)); }
  # The same seed gives the same output.
  "$tool" --random 200 --seed 3 --threshold 0.25 --max-clusters 12 --quiet >"$tmp/again"
  cmp -s "$tmp/out" "$tmp/again" || { echo "not reproducible"; failures=$((failures + 1)); }
  ;;
batch)
  run_ok --k 2 0,0 0.1,0 5,5 5.1,5
  grep -q '^batch: k = 2, [0-9]* passes, converged' "$tmp/out" || { echo "no batch line"; cat "$tmp/out"; failures=$((failures + 1)); }
  expect_line "$tmp/out" "clusters: 2"
  [ "$(grep -c '^ *[01]       2  ' "$tmp/out")" -eq 2 ] || { echo "cluster counts"; cat "$tmp/out"; failures=$((failures + 1)); }
  expect_line "$tmp/out" "point 0 (0, 0): cluster $(sed -n 's/^point 1 (0.1, 0): cluster //p' "$tmp/out")"
  run_ok --random 300 --k 7 --quiet --out "$tmp/csv"
  expect_line "$tmp/out" "clusters: 7"
  [ "$(wc -l <"$tmp/csv/centroids.csv")" -eq 8 ] || { echo "centroids.csv rows"; failures=$((failures + 1)); }
  ;;
bad-args)
  run_bad --bogus
  run_bad --threshold
  run_bad --threshold abc 1,1
  run_bad --threshold 0 1,1
  run_bad --max-clusters -3 1,1
  run_bad --max-clusters 99999 1,1
  run_bad --metric manhattan 1,1
  run_bad --dim 0 1
  run_bad 1,2,3
  run_bad 1,x
  run_bad --k 3 1,1 2,2
  run_bad --k 0 1,1
  run_bad
  printf '1 2\nnot a point\n' | "$tool" --stdin >/dev/null 2>"$tmp/err"
  [ $? -eq 2 ] && grep -q 'stdin line 2' "$tmp/err" || { echo "bad stdin line"; failures=$((failures + 1)); }
  ;;
plot)
  python=$3 script=$4
  run_ok --random 300 --k 6 --quiet --out "$tmp/csv"
  "$python" "$script" "$tmp/csv" >"$tmp/plot" 2>&1 || { cat "$tmp/plot"; failures=$((failures + 1)); }
  expect_png "$tmp/csv/kmeans.png"
  ;;
*)
  echo "unknown mode $mode"; exit 1 ;;
esac
tool_test_finish "$mode"
