# Fuzzing (README "Testing"). The checks live in one small library that two kinds of programs use:
# gbt_fuzz_replay, always built with the tests, replays the inputs kept under fuzz/regressions as a
# ctest test; with GBT_BUILD_FUZZERS (clang only) one libFuzzer target per entry point.
add_library(gbt_fuzz_entry STATIC FuzzScene.cpp FuzzPlan.cpp FuzzMesh.cpp FuzzProblem.cpp)
target_link_libraries(gbt_fuzz_entry PUBLIC gbt)
target_compile_definitions(gbt_fuzz_entry PRIVATE GBT_SOURCE_DIR="${PROJECT_SOURCE_DIR}")

if(GBT_BUILD_TESTS)
  add_executable(gbt_fuzz_replay ReplayMain.cpp)
  target_link_libraries(gbt_fuzz_replay PRIVATE gbt_fuzz_entry)
  add_test(NAME FuzzRegressions COMMAND gbt_fuzz_replay ${CMAKE_CURRENT_SOURCE_DIR}/regressions)
  set_tests_properties(FuzzRegressions PROPERTIES TIMEOUT 300)
endif()

if(GBT_BUILD_FUZZERS)
  if(NOT CMAKE_CXX_COMPILER_ID STREQUAL "Clang")
    message(FATAL_ERROR "GBT_BUILD_FUZZERS needs clang (libFuzzer); configure with -DCMAKE_CXX_COMPILER=clang++-14")
  endif()
  foreach(target scene plan mesh problem)
    string(SUBSTRING ${target} 0 1 first)
    string(TOUPPER ${first} first)
    string(SUBSTRING ${target} 1 -1 rest)
    add_executable(fuzz_${target} FuzzTarget.cpp)
    target_compile_definitions(fuzz_${target} PRIVATE GBT_FUZZ_CHECK=check${first}${rest})
    target_link_libraries(fuzz_${target} PRIVATE gbt_fuzz_entry)
    target_link_options(fuzz_${target} PRIVATE -fsanitize=fuzzer)
  endforeach()
endif()
