#!/usr/bin/env bash
# Builds the gbt command line (Release) and plans the bundled default scene:
# writes plan.json and plan.svg into the current directory.
set -euo pipefail
root="$(cd "$(dirname "$0")/.." && pwd)"
jobs="${GBT_JOBS:-2}"
cmake -S "$root" -B "$root/build" -DCMAKE_BUILD_TYPE=Release >/dev/null
cmake --build "$root/build" -j"$jobs" --target gbt_cli
"$root/build/gbt" plan --out plan.json --svg plan.svg "$@"
