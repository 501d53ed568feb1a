#!/bin/bash
# check_seed_host.sh THREEFOLD ICD_DIR OUT_DIR DESIGN STREAM_ARGS...
# The seed design's PoCL host program (`threefold run --target pocl`: real OpenCL host code)
# run unchanged on PoCL and on the threefold platform's golden and model devices (the loader
# pointed at ICD_DIR): the disparity events must be byte-identical.
set -u
threefold=$1 icd=$2 out=$3 design=$4
shift 4
mkdir -p "$out"
failed=0
run() {  # run LABEL ENV...
  local label=$1
  shift
  if ! env "$@" "$threefold" run --design "$design" --target pocl "${stream[@]}" \
      -o "$out/$design.$label" >"$out/$design.$label.log" 2>&1; then
    echo "$design on $label failed:"; tail -20 "$out/$design.$label.log"; failed=1
  fi
}
stream=("$@")
run pocl OCL_ICD_VENDORS=/etc/OpenCL/vendors
run golden OCL_ICD_VENDORS="$icd" THREEFOLD_DEVICES=golden THREEFOLD_QUIET=1
run model OCL_ICD_VENDORS="$icd" THREEFOLD_DEVICES=model THREEFOLD_QUIET=1 \
  THREEFOLD_REPORT="$out/$design.model.report.json"
[ $failed = 0 ] || exit 1
for label in golden model; do
  if ! cmp "$out/$design.pocl.bin" "$out/$design.$label.bin"; then
    echo "$design: the threefold $label device's disparity events differ from PoCL's"; failed=1
  fi
done
grep "ran as" "$out/$design."{pocl,golden,model}.log
[ $failed = 0 ] && echo "$design: byte-identical disparity events on PoCL, golden and model" \
  "($(stat -c %s "$out/$design.pocl.bin") bytes)"
exit $failed
