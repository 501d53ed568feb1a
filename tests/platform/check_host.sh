#!/bin/bash
# check_host.sh NAME WHAT ICD_DIR OUT_DIR AOCX SOURCE HOST [HOST_FLAGS...]
# Runs an unmodified OpenCL host program on the threefold platform's devices (the loader pointed
# at ICD_DIR: OCL_ICD_VENDORS) and, for `pocl-golden-model`, on PoCL with the kernel source:
#   pocl-golden-model  exit 0 everywhere and the same stdout on PoCL, golden and model
#   golden-model       exit 0 on both threefold devices and the same stdout
#   status=N           exit status N on both threefold devices (a deadlock's is 4)
# Each run's stdout and stderr stay in OUT_DIR as NAME.DEVICE.out/.err for a look afterwards.
# CHECK_HOST_DEVICES (default "golden model") names the threefold devices to run on.
set -u
name=$1 what=$2 icd=$3 out=$4 aocx=$5 source=$6 host=$7
shift 7
mkdir -p "$out"
failed=0

run() {  # run LABEL EXPECTED_STATUS ENV... -- ARGS...
  local label=$1 expected=$2
  shift 2
  local env=()
  while [ "$1" != "--" ]; do env+=("$1"); shift; done
  shift
  env "${env[@]}" "$host" "$@" >"$out/$name.$label.out" 2>"$out/$name.$label.err"
  local status=$?
  if [ "$status" != "$expected" ]; then
    echo "$name on $label: exit status $status, expected $expected"
    sed 's/^/  | /' "$out/$name.$label.err" | tail -40
    failed=1
  fi
}

case "$what" in
  pocl-golden-model | golden-model) expected=0 ;;
  status=*) expected=${what#status=} ;;
  *) echo "check_host.sh: unknown check '$what'"; exit 2 ;;
esac
threefold=(OCL_ICD_VENDORS="$icd" THREEFOLD_QUIET=1)
read -r -a labels <<<"${CHECK_HOST_DEVICES:-golden model}"
for device in "${labels[@]}"; do
  run "$device" "$expected" "${threefold[@]}" THREEFOLD_DEVICES="$device" -- --aocx "$aocx" "$@"
done
if [ "$what" = pocl-golden-model ]; then
  run pocl 0 OCL_ICD_VENDORS=/etc/OpenCL/vendors -- --source "$source" \
    --platform "Portable Computing Language" "$@"
  labels=(pocl golden model)
fi
if [ "$expected" = 0 ]; then
  for label in "${labels[@]}"; do
    if ! cmp -s "$out/$name.${labels[0]}.out" "$out/$name.$label.out"; then
      echo "$name: stdout on ${labels[0]} and $label differ:"
      diff "$out/$name.${labels[0]}.out" "$out/$name.$label.out" | head -20
      failed=1
    fi
  done
  [ $failed = 0 ] && echo "$name: identical on ${labels[*]}:" && cat "$out/$name.${labels[0]}.out"
fi
exit $failed
