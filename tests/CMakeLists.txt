find_package(GTest REQUIRED)
include(GoogleTest)
file(GLOB_RECURSE GBT_TEST_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
list(FILTER GBT_TEST_SOURCES EXCLUDE REGEX ".*/support/.*")
file(GLOB GBT_TEST_SUPPORT CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/support/*.cpp)
add_executable(gbt_tests ${GBT_TEST_SOURCES} ${GBT_TEST_SUPPORT})
target_include_directories(gbt_tests PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(gbt_tests PRIVATE gbt gbt_study GTest::gtest GTest::gtest_main yaml-cpp nlohmann_json::nlohmann_json
  assimp::assimp)
target_compile_definitions(gbt_tests PRIVATE
  GBT_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
  GBT_CLI="$<TARGET_FILE:gbt_cli>"
  GBT_TEST_CACHE_DIR="${CMAKE_CURRENT_BINARY_DIR}/decomposition-cache")
# The tests run the CLI. With Ninja its executable is a dependency of the test program's link step
# only, so that the test units compile while the CLI is still being compiled and linked
# (add_dependencies holds every unit of a target back until its dependencies are linked); Make
# cannot build a file of another target's rule, so there add_dependencies stays.
if(CMAKE_GENERATOR MATCHES "Ninja")
  set_property(TARGET gbt_tests APPEND PROPERTY LINK_DEPENDS $<TARGET_FILE:gbt_cli>)
else()
  add_dependencies(gbt_tests gbt_cli)
endif()
gbt_precompile_headers(gbt_tests <random> <gtest/gtest.h>)
gtest_discover_tests(gbt_tests DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 600)
# ctest -j starts the tests in decreasing COST (or, once a build folder has run them, their measured
# times): cmake/GbtTestCosts.cmake gives the long ones theirs, so that a fresh build (CI) starts them
# first instead of last and no core waits alone at the end of the suite. It is read after the tests
# gtest_discover_tests found; names it lists that do not exist are ignored.
set_property(DIRECTORY APPEND PROPERTY TEST_INCLUDE_FILES ${PROJECT_SOURCE_DIR}/cmake/GbtTestCosts.cmake)

# The installed package: `cmake --install` into a staging prefix, then examples/consumer builds
# against it with find_package(gbt) and plans examples/scenes/env1_open.yaml (5000 iterations of
# SST, solved with the scene's seed).
get_target_property(GBT_CXX_LAUNCHER gbt CXX_COMPILER_LAUNCHER)
if(NOT GBT_CXX_LAUNCHER)
  set(GBT_CXX_LAUNCHER "")
endif()
add_test(NAME InstalledPackageConsumer
  COMMAND ${CMAKE_COMMAND}
    -DBUILD_DIR=${PROJECT_BINARY_DIR}
    -DSOURCE_DIR=${PROJECT_SOURCE_DIR}
    -DWORK_DIR=${CMAKE_CURRENT_BINARY_DIR}/consumer
    -DCXX_COMPILER=${CMAKE_CXX_COMPILER}
    -DBUILD_TYPE=$<CONFIG>
    -DLAUNCHER=${GBT_CXX_LAUNCHER}
    -DSCENE=${PROJECT_SOURCE_DIR}/examples/scenes/env1_open.yaml
    -DITERATIONS=5000
    -P ${CMAKE_CURRENT_SOURCE_DIR}/consumer/ConsumerTest.cmake)
# COST: its seconds in a Release run (cmake/GbtTestCosts.cmake says why).
set_tests_properties(InstalledPackageConsumer PROPERTIES TIMEOUT 300 COST 18)

# The module dependency graph (include/gbt/<module>, src/<module>): no cycle, io and planning
# independent of each other in both directions (both build on problem/), and model below risk (the
# normal CDF it needs is in util/).
add_test(NAME ModuleGraph
  COMMAND ${CMAKE_COMMAND} -DSOURCE_DIR=${PROJECT_SOURCE_DIR} "-DFORBIDDEN=io>planning;planning>io;model>risk"
    -P ${CMAKE_CURRENT_SOURCE_DIR}/modules/ModuleGraph.cmake)
