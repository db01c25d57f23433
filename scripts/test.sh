#!/usr/bin/env bash
# Builds gbt (Release) and runs the whole test suite with ctest. Used by the README and by CI.
set -euo pipefail
cd "$(dirname "$0")/.."
jobs="${GBT_JOBS:-2}"
. scripts/generator.sh
gbt_pick_generator build
cmake -S . -B build -DCMAKE_BUILD_TYPE=Release
cmake --build build -j"$jobs"
ctest --test-dir build --output-on-failure -j"$jobs"
