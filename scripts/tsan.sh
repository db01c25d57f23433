#!/usr/bin/env bash
# Runs gbt's concurrent geometry code under ThreadSanitizer: the parallel decomposition of mesh
# components (one CGAL Nef decomposition, fast cover or thin shell per component and thread) in
# ConvexDecompositionTest (ExactDecompositionsRunConcurrently: three exact decompositions at once)
# and CorpusTest (every corpus mesh decomposed on one thread per core).
#
#   scripts/tsan.sh [gtest filter]      (default: 'ConvexDecompositionTest.*:CorpusTest.*')
#
# Builds, in build-tsan (GBT_TSAN_BUILD_DIR), the geometry module with util (all it needs) and one
# small test program of these two test files only (a wrapper project: neither the rest of the
# library nor the full suite is compiled), with clang-14, -fsanitize=thread, -O1 and line tables;
# any report fails the run (halt_on_error). GMP and MPFR (CGAL's exact number types) are system
# libraries, not instrumented: TSan sees neither their accesses nor races inside them. Not part of
# CI: building takes about ten minutes on two cores.
set -euo pipefail
cd "$(dirname "$0")/.."
src="$PWD"
dir="${GBT_TSAN_BUILD_DIR:-build-tsan}"
filter="${1:-ConvexDecompositionTest.*:CorpusTest.*}"
mkdir -p "$dir/wrapper"
cat >"$dir/wrapper/CMakeLists.txt" <<EOF
cmake_minimum_required(VERSION 3.16)
project(gbt_tsan CXX)
set(CMAKE_CXX_STANDARD 17)
list(APPEND CMAKE_MODULE_PATH "$src/cmake")
include(GbtDependencies)
find_package(Threads REQUIRED)
find_package(GTest REQUIRED)
# CGAL in its own library, as in the project's build (its -frounding-math stays there).
add_library(tsan_cgal STATIC "$src/src/geometry/cgal/PolygonPartition.cpp"
  "$src/src/geometry/cgal/ConvexDecomposition3.cpp" "$src/src/geometry/cgal/MeshRepair.cpp")
target_include_directories(tsan_cgal PRIVATE "$src/include")
target_link_libraries(tsan_cgal PRIVATE CGAL::CGAL Eigen3::Eigen)
file(GLOB geometry "$src/src/geometry/*.cpp" "$src/src/util/*.cpp")
add_library(tsan_geometry STATIC \${geometry})
target_include_directories(tsan_geometry PUBLIC "$src/include")
target_link_libraries(tsan_geometry PUBLIC gbt::ompl Eigen3::Eigen Threads::Threads
  PRIVATE tsan_cgal assimp::assimp fcl)
add_executable(gbt_tsan_tests "$src/tests/geometry/ConvexDecompositionTest.cpp"
  "$src/tests/geometry/CorpusTest.cpp" "$src/tests/support/SyntheticMeshes.cpp")
target_include_directories(gbt_tsan_tests PRIVATE "$src/tests")
target_link_libraries(gbt_tsan_tests PRIVATE tsan_geometry GTest::gtest GTest::gtest_main)
target_compile_definitions(gbt_tsan_tests PRIVATE GBT_SOURCE_DIR="$src")
EOF
flags="-O1 -gline-tables-only -fno-omit-frame-pointer -fsanitize=thread"
cmake -S "$dir/wrapper" -B "$dir" -DCMAKE_BUILD_TYPE=RelWithDebInfo -DCMAKE_CXX_COMPILER=clang++-14 \
    -DCMAKE_CXX_FLAGS_RELWITHDEBINFO="$flags" -DCMAKE_EXE_LINKER_FLAGS="-fsanitize=thread" >/dev/null
start=$(date +%s)
cmake --build "$dir" -j"${GBT_JOBS:-2}" --target gbt_tsan_tests
echo "tsan: built in $(($(date +%s) - start)) s" >&2
export TSAN_OPTIONS="${TSAN_OPTIONS:-halt_on_error=1:second_deadlock_stack=1}"
start=$(date +%s)
"$dir/gbt_tsan_tests" --gtest_filter="$filter"
echo "tsan: tests ran in $(($(date +%s) - start)) s" >&2
