#!/usr/bin/env bash
# check_sweep.sh THREEFOLD SPEC WORK MODE
#   local:  a sweep with -j 2 writes a result per point, every point equal to the software
#           reference; run again it runs nothing (no point file is rewritten) and gathers the same
#           results files.
#   slurm:  the same sweep as a job array on a one-node Slurm cluster (one_node_slurm.sh) gives
#           the same results.json and results.csv, byte for byte, as a local run.
set -euo pipefail
threefold=$1 spec=$2 work=$3 mode=$4
here=$(cd "$(dirname "$0")" && pwd)
rm -rf "$work"
mkdir -p "$work"
"$threefold" sweep "$spec" -o "$work/local" -j 2 >"$work/local.log"
points=$(ls "$work/local/points" | wc -l)
rows=$(($(wc -l <"$work/local/results.csv") - 1))
[[ $points -eq $rows && $rows -gt 0 ]] || { echo "expected one point file per row: $points files, $rows rows" >&2; exit 1; }
python3 - "$work/local/results.json" <<'PY'
import json, sys
points = json.load(open(sys.argv[1]))["points"]
# A point with one-entry rings must fail with the overflow; every other must run and equal the
# software reference.
too_small = [p for p in points if p["parameters"].get("AGG_QUEUE_DEPTH") == "1"]
others = [p for p in points if p not in too_small]
bad = [p["parameters"] for p in others if "error" in p or not p.get("identical_to_reference")]
if bad:
    sys.exit(f"points that failed or differ from the reference: {bad}")
for p in too_small:
    if "overflowed" not in p.get("error", ""):
        sys.exit(f"a point with one-entry rings did not fail with the overflow: {p}")
PY
case $mode in
  local)
    before=$(stat -c '%n %Y %s' "$work/local/points/"*)
    cp "$work/local/results.json" "$work/first.json"
    sleep 1
    "$threefold" sweep "$spec" -o "$work/local" -j 2 >"$work/again.log"
    after=$(stat -c '%n %Y %s' "$work/local/points/"*)
    [[ "$before" == "$after" ]] || { echo "a resumed sweep ran points again" >&2; exit 1; }
    cmp "$work/first.json" "$work/local/results.json"
    ;;
  slurm)
    "$here/one_node_slurm.sh" "$threefold" sweep "$spec" -o "$work/slurm" --slurm --time=00:10:00 \
      >"$work/slurm.log"
    cmp "$work/local/results.json" "$work/slurm/results.json"
    cmp "$work/local/results.csv" "$work/slurm/results.csv"
    ;;
  *) echo "mode: local or slurm" >&2; exit 2 ;;
esac
echo "sweep $mode: $rows points, results as expected"
