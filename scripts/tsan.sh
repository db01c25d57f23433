#!/usr/bin/env bash
# Runs gbt's concurrent geometry code under ThreadSanitizer: the parallel decomposition of mesh
# components (one CGAL Nef decomposition, fast cover or thin shell per component and thread) in
# ConvexDecompositionTest (ExactDecompositionsRunConcurrently: three exact decompositions at once)
# and CorpusTest (every corpus mesh decomposed on one thread per core).
#
#   scripts/tsan.sh [gtest filter]      (default: 'ConvexDecompositionTest.*:CorpusTest.*')
#
# Builds, in build-tsan (GBT_TSAN_BUILD_DIR), the library and one small test program of only these
# two test files (a wrapper project around this one: the full suite is not compiled), with
# clang-14, -fsanitize=thread, -O1 and line tables; any report fails the run (halt_on_error).
# GMP and MPFR (CGAL's exact number types) are system libraries, not instrumented: TSan sees
# neither their accesses nor races inside them. Not part of CI (building takes about ten minutes
# on two cores).
set -euo pipefail
cd "$(dirname "$0")/.."
src="$PWD"
dir="${GBT_TSAN_BUILD_DIR:-build-tsan}"
filter="${1:-ConvexDecompositionTest.*:CorpusTest.*}"
mkdir -p "$dir/wrapper"
cat >"$dir/wrapper/CMakeLists.txt" <<EOF
cmake_minimum_required(VERSION 3.16)
project(gbt_tsan CXX)
add_subdirectory("$src" gbt)
find_package(GTest REQUIRED)
add_executable(gbt_tsan_tests "$src/tests/geometry/ConvexDecompositionTest.cpp" "$src/tests/geometry/CorpusTest.cpp"
  "$src/tests/support/SyntheticMeshes.cpp")
target_include_directories(gbt_tsan_tests PRIVATE "$src/tests")
target_link_libraries(gbt_tsan_tests PRIVATE gbt GTest::gtest GTest::gtest_main)
target_compile_definitions(gbt_tsan_tests PRIVATE GBT_SOURCE_DIR="$src")
EOF
flags="-O1 -gline-tables-only -fno-omit-frame-pointer -fsanitize=thread"
cmake -S "$dir/wrapper" -B "$dir" -DCMAKE_BUILD_TYPE=RelWithDebInfo -DCMAKE_CXX_COMPILER=clang++-14 \
    -DCMAKE_CXX_FLAGS_RELWITHDEBINFO="$flags" -DCMAKE_EXE_LINKER_FLAGS="-fsanitize=thread" \
    -DGBT_BUILD_TESTS=OFF -DGBT_BUILD_BENCHMARKS=OFF -DGBT_BUILD_EXAMPLES=OFF -DGBT_BUILD_PYTHON=OFF \
    -DGBT_BUILD_FUZZERS=OFF >/dev/null
start=$(date +%s)
cmake --build "$dir" -j"${GBT_JOBS:-2}" --target gbt_tsan_tests
echo "tsan: built in $(($(date +%s) - start)) s" >&2
export TSAN_OPTIONS="${TSAN_OPTIONS:-halt_on_error=1:second_deadlock_stack=1}"
start=$(date +%s)
GBT_CACHE_DIR="$PWD/$dir/cache" "$dir/gbt_tsan_tests" --gtest_filter="$filter"
echo "tsan: tests ran in $(($(date +%s) - start)) s" >&2
