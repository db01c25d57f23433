# Google Benchmark micro-benchmarks of gbt's hot paths and the belief-SST iteration rate.
# Build: cmake --build build --target gbt_bench; run: build/bench/gbt_bench (see bench/README.md).
find_package(benchmark REQUIRED)

add_executable(gbt_bench
  main.cpp
  common.cpp
  ellipsoid.cpp
  culling.cpp
  micro.cpp
  planner.cpp
  sim.cpp
  unicycle.cpp
  decompose.cpp
  lambda.cpp
  rrbt.cpp)
target_link_libraries(gbt_bench PRIVATE gbt benchmark::benchmark)
target_compile_options(gbt_bench PRIVATE -Wall -Wextra)
gbt_precompile_headers(gbt_bench <random> <benchmark/benchmark.h>)
target_compile_definitions(gbt_bench PRIVATE GBT_SOURCE_DIR="${PROJECT_SOURCE_DIR}")

# The full-size meshes of the corpus (scripts/generate_corpus.py: the twisted 10 080-face solid,
# the 136 272-triangle city and the 30 210-triangle world) are generated into the build folder,
# not committed.
find_package(Python3 COMPONENTS Interpreter)
if(Python3_Interpreter_FOUND)
  set(GBT_CORPUS_DIR ${CMAKE_CURRENT_BINARY_DIR}/corpus)
  add_custom_command(OUTPUT ${GBT_CORPUS_DIR}/twisted.obj ${GBT_CORPUS_DIR}/city.obj ${GBT_CORPUS_DIR}/world.obj
    COMMAND Python3::Interpreter ${PROJECT_SOURCE_DIR}/scripts/generate_corpus.py --out ${GBT_CORPUS_DIR} twisted city
      world
    DEPENDS ${PROJECT_SOURCE_DIR}/scripts/generate_corpus.py
    COMMENT "Generating the full-size mesh corpus in ${GBT_CORPUS_DIR}")
  add_custom_target(gbt_corpus DEPENDS ${GBT_CORPUS_DIR}/twisted.obj ${GBT_CORPUS_DIR}/city.obj
    ${GBT_CORPUS_DIR}/world.obj)
  add_dependencies(gbt_bench gbt_corpus)
  target_compile_definitions(gbt_bench PRIVATE GBT_CORPUS_DIR="${GBT_CORPUS_DIR}")
endif()
