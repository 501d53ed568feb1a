#!/usr/bin/env bash
# `make cosim`: the RTL co-simulation of the channels design on the bundled scene (at the RTL's
# design point, II 1, and at the II the estimator gives the kernel, 4), with the RTL's FST and
# GTKWave save file in waveforms/, then the yosys area check.
set -euo pipefail
build_dir=${1:-build}
scene="$build_dir/scene"
echo "== co-simulation at the RTL's II 1 (FST of the RTL in waveforms/level_producer.fst)"
"$build_dir/threefold-cosim" --waves waveforms/level_producer.fst "$scene/left.dat" "$scene/right.dat"
echo
echo "== co-simulation at II 4, the estimator's II for the kernel's loop"
"$build_dir/threefold-cosim" --rtl-ii 4 "$scene/left.dat" "$scene/right.dat"
echo
"$build_dir/threefold-cosim" --area
