#!/usr/bin/env bash
# Runs every libFuzzer target of a fuzz build (tests/fuzz) for SECONDS each, from its seeds plus
# what earlier runs found (kept under the build folder). The readers' seeds are in
# tests/fuzz/corpus/<target>/; the others start from the repo's own files of their kind. Each
# target first reruns its earlier findings, tests/fuzz/regressions/<target>/.
# Exit 1 at the first target that finds a failure; its reproducer stays in the build folder.
set -euo pipefail
build_dir=$1
seconds=${2:-30}
root=$(cd "$(dirname "$0")/.." && pwd)
targets=(dat evt2 evt3 text csv testbench sweep board costs frontend)
seeds_of() {
  case $1 in
    testbench) echo "$root/tests/testbenches" ;;
    sweep) echo "$root/testbench/sweeps" ;;
    board | costs) echo "$root/model/data" ;;
    frontend) echo "$root/tests/kernels/sdk" ;;
    *) echo "$root/tests/fuzz/corpus/$1" ;;
  esac
}
# On a terminal, a progress line while a target runs (target i of n, its seconds, time left in
# all); nothing of it otherwise.
progress() {
  local index=$1 target=$2 pid=$3 start=$SECONDS
  while kill -0 "$pid" 2>/dev/null; do
    local done_s=$((SECONDS - start > seconds ? seconds : SECONDS - start))  # + its start-up
    local left_s=$(((${#targets[@]} - index) * seconds + seconds - done_s))
    printf '\r  fuzz %d/%d %-10s %3ds of %ds, about %ds left in all ' "$index" "${#targets[@]}" \
      "$target" "$done_s" "$seconds" "$((left_s > 0 ? left_s : 0))"
    sleep 1
  done
  printf '\r%78s\r' ""
}
# FUZZ_SKIP: targets left out (space-separated), e.g. one with an open finding.
index=0
for target in "${targets[@]}"; do
  index=$((index + 1))
  if [[ " ${FUZZ_SKIP:-} " == *" $target "* ]]; then
    echo "fuzz_$target: skipped (FUZZ_SKIP)"
    continue
  fi
  binary="$build_dir/tests/fuzz/fuzz_$target"
  [[ -x "$binary" ]] || { echo "fuzz: $binary is not built"; exit 1; }
  work="$build_dir/fuzz-corpus/$target"
  artifacts="$build_dir/fuzz-artifacts/$target/"
  mkdir -p "$work" "$artifacts"
  # What earlier fuzzing found (tests/fuzz/regressions/<target>/), each run once first.
  regressions="$root/tests/fuzz/regressions/$target"
  if [[ -d "$regressions" ]] && ! "$binary" "$regressions"/* > "$work.regressions.log" 2>&1; then
    grep -E '^(==[0-9]+==|SUMMARY|.*runtime error)' "$work.regressions.log" | head -20 || true
    echo "fuzz_$target: an earlier finding fails again: $work.regressions.log"
    exit 1
  fi
  set +e
  # -rss_limit_mb: the front end's target links clang and LLVM. -malloc_limit_mb makes one
  # oversized allocation a failure at once, with its stack; -timeout, one slow input. The outer
  # timeout keeps a stuck report from stalling `make test`.
  timeout --signal=KILL $((seconds + 120)) "$binary" -max_total_time="$seconds" \
    -print_final_stats=1 -rss_limit_mb=4096 -malloc_limit_mb=2048 -timeout=20 \
    -artifact_prefix="$artifacts" "$work" "$(seeds_of "$target")" > "$work.log" 2>&1 &
  pid=$!
  [[ -t 1 ]] && progress "$index" "$target" "$pid"
  wait "$pid"
  status=$?
  set -e
  runs=$(grep -m1 -o 'stat::number_of_executed_units: *[0-9]*' "$work.log" | grep -o '[0-9]*$' || echo 0)
  echo "fuzz_$target: ${seconds}s, $runs inputs run"
  if [[ $status -ne 0 ]]; then
    grep -E '^(==[0-9]+==|SUMMARY|.*runtime error)' "$work.log" | head -20 || true
    echo "fuzz_$target found a failure: $work.log, reproducer in $artifacts"
    exit 1
  fi
done
echo "fuzz: no failures"
