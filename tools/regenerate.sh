#!/usr/bin/env bash
# Regenerates the checked-in solver packages in generated/ with the generator of a build tree
# (default build/release; run `cmake --workflow --preset release` first): the reference problem
# paper-rmpc and the closed loop's whole-arm-rmpc, both for the default arm at N = 20.
set -euo pipefail
cd "$(dirname "$0")/.."
build=${1:-build/release}
for formulation in paper-rmpc whole-arm-rmpc; do
  "$build/runtime/codegen_tool/rmpc-codegen" --config examples/arms/default-arm.toml --horizon 20 \
    --formulation "$formulation" --out generated/default-arm
done
