find_package(GTest REQUIRED)
include(GoogleTest)
file(GLOB_RECURSE GBT_TEST_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
list(FILTER GBT_TEST_SOURCES EXCLUDE REGEX ".*/support/.*")
file(GLOB GBT_TEST_SUPPORT CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/support/*.cpp)
add_executable(gbt_tests ${GBT_TEST_SOURCES} ${GBT_TEST_SUPPORT})
target_include_directories(gbt_tests PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(gbt_tests PRIVATE gbt GTest::gtest GTest::gtest_main yaml-cpp nlohmann_json::nlohmann_json
  assimp::assimp)
target_compile_definitions(gbt_tests PRIVATE
  GBT_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
  GBT_CLI="$<TARGET_FILE:gbt_cli>")
add_dependencies(gbt_tests gbt_cli)
gtest_discover_tests(gbt_tests DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 600)
