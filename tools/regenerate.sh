#!/usr/bin/env bash
# Regenerates the checked-in solver packages in generated/ with the generator of a build tree
# (default build/release; run `cmake --workflow --preset release` first).
set -euo pipefail
cd "$(dirname "$0")/.."
build=${1:-build/release}
"$build/codegen/rmpc-codegen" --config examples/arms/default-arm.toml --horizon 20 \
  --out generated/default-arm
