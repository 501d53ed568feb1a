#!/usr/bin/env bash
# The main job on the bundled default input. Each issue extends it.
set -euo pipefail
build_dir=${1:-build}
tf="$build_dir/threefold"
streams="$(cd "$(dirname "$0")/.." && pwd)/../shared/streams"
if [[ -d "$streams" ]]; then
  echo "== threefold info on the shared recordings"
  "$tf" info "$streams/gen3_640x480.evt2.raw" "$streams/gen41_1280x720.evt3.raw" "$streams/ncars_sample.cd.dat"
  "$tf" info --left-camera 1 "$streams/nstlogo_disp12-8-3.stereo.txt"
fi
