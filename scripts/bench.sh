#!/usr/bin/env bash
# The benchmarks behind the issues' speed targets, each printing its own figures.
set -euo pipefail
build_dir=${1:-build}
echo "== stream decoding, one core (events_per_s)"
"$build_dir/tests/bench/io_bench" --benchmark_counters_tabular=true --benchmark_min_time=0.5
echo
echo "== software reference on the bundled scene, one core, B = 2, D = 32"
"$build_dir/tests/bench/reference_bench" --benchmark_counters_tabular=true --benchmark_min_time=1
echo
echo "== the seed designs on golden and pocl, bundled scene (one run each; the deadline scan dominates)"
scene="$build_dir/scene"
printf "%-10s %-7s %14s %14s   %s\n" design target "input rate" "display rate" "ran as"
for design in simple hostpipes combined channels; do
  for target in golden pocl; do
    out=$("$build_dir/threefold" run --design "$design" --target "$target" "$scene/left.dat" "$scene/right.dat")
    input=$(sed -n 's/^  input rate *//p' <<<"$out")
    display=$(sed -n 's/^  display rate *\([^(]*\).*/\1/p' <<<"$out")
    mode=$(sed -n 's/^  ran as *//p' <<<"$out")
    printf "%-10s %-7s %14s %14s   %s\n" "$design" "$target" "$input" "$display" "$mode"
  done
done
