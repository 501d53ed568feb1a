#!/usr/bin/env bash
# The benchmarks behind the issues' speed targets, each printing its own figures.
set -euo pipefail
build_dir=${1:-build}
echo "== stream decoding, one core (events_per_s)"
"$build_dir/tests/bench/io_bench" --benchmark_counters_tabular=true --benchmark_min_time=0.5
echo
echo "== software reference on the bundled scene, one core, B = 2, D = 32"
"$build_dir/tests/bench/reference_bench" --benchmark_counters_tabular=true --benchmark_min_time=1
