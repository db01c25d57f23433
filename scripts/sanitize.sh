#!/usr/bin/env bash
# Builds gbt with AddressSanitizer + UndefinedBehaviorSanitizer (see scripts/sanitizer-build.sh;
# build dir build-asan) and runs the test suite under them; any finding fails its test. The three
# CGAL translation units (gbt_cgal) compile with ASan but without UBSan (CMakeLists.txt says why).
# Left out, with the reason:
#   InstalledPackageConsumer  builds a consumer against the installed package without the
#                             sanitizer flags (packaging, covered by scripts/test.sh)
#   PaperEnvironments, MeshWorlds, ExecutesSafely
#                             long fixed-iteration planning runs (10^4 to 10^6 iterations; the
#                             last also simulate 10^4 closed-loop rollouts per example scene), one
#                             to two minutes each in a Debug+ASan build; the same planners,
#                             checkers, meshes and simulator run under the sanitizers in the
#                             shorter planner, thin-wall, re-planning, RRBT, corpus and closed-loop
#                             tests, and these runs themselves pass in the Release suite
#                             (scripts/test.sh)
#   Culling.BoundIsSoundAgainstMonteCarlo, ClosedLoopSimulatorTest.FinalCovarianceMatchesSigmaPlusLambda
#                             Monte Carlo studies of 10^5 to 10^6 samples (three and one minutes
#                             under ASan); their code runs under the sanitizers in the shorter
#                             culling and simulator tests, and they pass in the Release suite
# GBT_SANITIZE_EXCLUDE replaces this ctest -E regex; extra arguments go to ctest (e.g. -R Scene).
set -euo pipefail
cd "$(dirname "$0")/.."
. scripts/sanitizer-build.sh
exclude="${GBT_SANITIZE_EXCLUDE:-InstalledPackageConsumer|PaperEnvironments|MeshWorlds|ExecutesSafely|Culling.BoundIsSoundAgainstMonteCarlo$|FinalCovarianceMatchesSigmaPlusLambda}"
start=$(date +%s)
gbt_sanitizer_build gbt_tests gbt_cli gbt_fuzz_replay
echo "sanitize: built in $(($(date +%s) - start)) s" >&2
start=$(date +%s)
ctest --test-dir "$gbt_sanitizer_dir" --output-on-failure -j"${GBT_JOBS:-2}" -E "$exclude" "$@"
echo "sanitize: tests ran in $(($(date +%s) - start)) s" >&2
