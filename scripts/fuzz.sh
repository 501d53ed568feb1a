#!/usr/bin/env bash
# Runs every reader's fuzzer for a bounded time from the seeds in tests/fuzz/corpus/.
set -euo pipefail
build_dir=$1
seconds=${2:-30}
root=$(cd "$(dirname "$0")/.." && pwd)
for reader in dat evt2 evt3; do
  work="$build_dir/fuzz-corpus/$reader"
  mkdir -p "$work"
  echo "fuzz_$reader: ${seconds}s from tests/fuzz/corpus/$reader"
  "$build_dir/tests/fuzz/fuzz_$reader" -max_total_time="$seconds" -print_final_stats=1 \
    "$work" "$root/tests/fuzz/corpus/$reader" 2>&1 | grep -E '^(stat::number_of_executed_units|stat::new_units_added|==[0-9]+==|SUMMARY)' || true
  [[ ${PIPESTATUS[0]} -eq 0 ]] || { echo "fuzz_$reader found a failure (see $build_dir)"; exit 1; }
done
echo "fuzz: no failures"
