#!/usr/bin/env bash
# Installs what the project needs from Debian 12's packages (run as root). Idempotent: packages
# already present are left alone, and nothing is fetched when all are there.
set -euo pipefail
packages=(
  g++ gcc clang make cmake pkg-config ccache git
  libeigen3-dev libfmt-dev catch2 libtomlplusplus-dev
  coinor-libipopt-dev libsundials-dev libsuitesparse-dev
  gcc-arm-none-eabi libnewlib-arm-none-eabi qemu-system-arm
)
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
