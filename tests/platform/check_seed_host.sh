#!/bin/bash
# check_seed_host.sh THREEFOLD ICD_DIR OUT_DIR DESIGN HOST_WORK STREAM_ARGS...
# The seed design's PoCL host program (`threefold run --target pocl`: real OpenCL host code)
# run unchanged on PoCL and on the threefold platform's golden and model devices (the loader
# pointed at ICD_DIR): the disparity events must be byte-identical. And the model device's
# modelled time must be within 1% of `threefold run --target model`'s: its modelled time, less
# the host's own work where the host does it between the device's runs (HOST_WORK=serial; an
# OpenCL platform does not see it), or all of it where the host works beside the running
# kernels (HOST_WORK=beside: the host pipes design's host thread).
set -u
threefold=$1 icd=$2 out=$3 design=$4 host_work=$5
shift 5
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

model_args=()
for a in "${stream[@]}"; do [ "$a" = --pocl-mode ] || [ "$a" = concurrent ] || model_args+=("$a"); done
if ! "$threefold" run --design "$design" --target model "${model_args[@]}" -o "$out/$design.seed-model" \
    --timing-json "$out/$design.seed-model.json" >"$out/$design.seed-model.log" 2>&1; then
  echo "$design: threefold run --target model failed:"; tail -20 "$out/$design.seed-model.log"
  exit 1
fi
python3 - "$out/$design.seed-model.json" "$out/$design.model.report.json" "$host_work" <<'PY' || failed=1
import json, sys
seed, platform, host_work = json.load(open(sys.argv[1])), json.load(open(sys.argv[2])), sys.argv[3]
events = seed["input_events"]
modelled_us = seed["modelled_s"] * 1e6
host_us = seed["host_cycles"].get("host work", 0) / seed["clock_mhz"]
expected_us = modelled_us - host_us if host_work == "serial" else modelled_us
device_us = platform["modelled_device_us"]
error = abs(device_us - expected_us) / expected_us
print(f"threefold run --target model: modelled {modelled_us:.3f} us, host work {host_us:.3f} us "
      f"({host_work}); device time {expected_us:.3f} us, input rate {events / expected_us * 1e3:.1f} kev/s")
print(f"platform model device:        modelled device time {device_us:.3f} us, input rate "
      f"{events / device_us * 1e3:.1f} kev/s; difference {100 * error:.3f}% (limit 1%)")
sys.exit(0 if error < 0.01 else 1)
PY
exit $failed
