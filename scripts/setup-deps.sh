#!/usr/bin/env bash
# Installs the Debian packages threefold needs, then the npm packages of the HTML reports (Chart.js,
# inlined into every report, and playwright-core, which drives Debian's chromium in the report
# tests) into host/report/web/node_modules from its package-lock.json. Idempotent; prints nothing
# when all are present.
set -euo pipefail

packages=(
  build-essential cmake ninja-build pkg-config git
  libcli11-dev libfmt-dev nlohmann-json3-dev libpng-dev zlib1g-dev
  libgtest-dev libgmock-dev libbenchmark-dev
  clang-15 llvm-15-dev libclang-15-dev libclang-cpp15-dev libclang-common-15-dev libyaml-cpp-dev
  libsystemc-dev verilator yosys gtkwave
  pocl-opencl-icd ocl-icd-opencl-dev opencl-headers clinfo
  libgraphviz-dev nodejs npm chromium
  slurm-wlm munge
)

missing=()
for pkg in "${packages[@]}"; do
  status=$(dpkg-query -W -f='${Status}' "$pkg" 2>/dev/null || true)
  [[ "$status" == "install ok installed" ]] || missing+=("$pkg")
done
# A machine whose nodejs comes from elsewhere (NodeSource's package bundles npm) has node and npm.
if command -v node >/dev/null && command -v npm >/dev/null; then
  kept=()
  for pkg in "${missing[@]}"; do [[ "$pkg" == nodejs || "$pkg" == npm ]] || kept+=("$pkg"); done
  missing=("${kept[@]}")
fi

if ((${#missing[@]} > 0)); then
  echo "setup-deps: installing ${missing[*]}"
  sudo=""
  [[ $(id -u) -eq 0 ]] || sudo="sudo"
  export DEBIAN_FRONTEND=noninteractive
  $sudo apt-get update -qq
  $sudo apt-get install -y -qq --no-install-recommends "${missing[@]}" >/dev/null
  echo "setup-deps: done"
fi

# The lock copied into node_modules after a complete install tells whether it is still current.
web="$(dirname "$0")/../host/report/web"
stamp="$web/node_modules/.threefold-package-lock.json"
if ! cmp -s "$web/package-lock.json" "$stamp"; then
  echo "setup-deps: installing the reports' npm packages (host/report/web/package-lock.json)"
  (cd "$web" && npm ci --silent --no-audit --no-fund >/dev/null)
  cp "$web/package-lock.json" "$stamp"
  echo "setup-deps: done"
fi
