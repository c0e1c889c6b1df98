#!/usr/bin/env bash
# Installs what the project needs from Debian 12's packages (run as root). Idempotent: packages
# already present are left alone, and nothing is fetched when all are there.
set -euo pipefail
packages=(
  g++ gcc clang make cmake pkg-config ccache git
  clang-tidy clang-format  # the ci preset's source checks (clang_tidy, clang_format)
  dpkg-dev  # dpkg-shlibdeps, for the .deb's dependencies (cpack -G DEB)
  libeigen3-dev libfmt-dev catch2 libtomlplusplus-dev libgoogle-perftools-dev
  coinor-libipopt-dev libsundials-dev libsuitesparse-dev liblapack-dev libsqlite3-dev
  libopenmpi-dev openmpi-bin  # campaigns across MPI ranks (optional at build time)
  gcc-arm-none-eabi libnewlib-arm-none-eabi qemu-system-arm
  chromium  # the report's browser test (tests/report_browser_test.mjs)
)
# Node.js and npm for the report's front end (report/): Debian's unless some are already there.
command -v node >/dev/null || packages+=(nodejs)
command -v npm >/dev/null || packages+=(npm)
missing=()
for p in "${packages[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
if ((${#missing[@]})); then
  echo "install-deps: installing ${missing[*]}"
  export DEBIAN_FRONTEND=noninteractive
  apt-get update -qq
  apt-get install -y -qq --no-install-recommends "${missing[@]}"
else
  echo "install-deps: all ${#packages[@]} packages present"
fi

# The report's JavaScript libraries (three.js, uPlot, playwright-core), exactly as locked in
# report/package-lock.json; skipped when node_modules already matches the lock file.
report_dir="$(cd "$(dirname "${BASH_SOURCE[0]}")/../report" && pwd)"
stamp="$report_dir/node_modules/.rmpc-package-lock.json"
if cmp -s "$report_dir/package-lock.json" "$stamp"; then
  echo "install-deps: report/node_modules matches report/package-lock.json"
else
  echo "install-deps: npm ci in $report_dir"
  (cd "$report_dir" && npm ci --no-audit --no-fund)
  cp "$report_dir/package-lock.json" "$stamp"
fi
