cmake_minimum_required(VERSION 3.16)
project(gbt VERSION 0.1.0 LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

option(GBT_BUILD_TESTS "Build the GoogleTest suite" ON)
option(GBT_BUILD_BENCHMARKS "Build the Google Benchmark micro-benchmarks" ON)
option(GBT_BUILD_EXAMPLES "Build the example programs under examples/" ON)
option(GBT_BUILD_FUZZERS "Build the libFuzzer targets under fuzz/ (clang only; see scripts/fuzz.sh)" OFF)
option(GBT_BUILD_PYTHON "Build the Python module gbt (skipped with a message if pybind11 or Python is missing)" ON)

list(APPEND CMAKE_MODULE_PATH ${CMAKE_CURRENT_SOURCE_DIR}/cmake)
include(GbtDependencies)
include(GbtPrecompiledHeaders)
find_package(Threads REQUIRED)

# --- CGAL lives in its own internal static library (docs/dependencies.md): CGAL::CGAL adds
# -frounding-math to whatever links it, which breaks Boost.Math's erf_inv in Release builds.
# The library below links it PRIVATE and gbt links the library PRIVATE, so the flag never
# reaches the risk code.
add_library(gbt_cgal STATIC src/geometry/cgal/PolygonPartition.cpp src/geometry/cgal/ConvexDecomposition3.cpp
  src/geometry/cgal/MeshRepair.cpp)
target_include_directories(gbt_cgal PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(gbt_cgal PRIVATE CGAL::CGAL Eigen3::Eigen)
set_target_properties(gbt_cgal PROPERTIES POSITION_INDEPENDENT_CODE ON)
# Sanitizer builds (scripts/sanitize.sh): UBSan is off for CGAL's sources, AddressSanitizer (and
# the fuzz coverage) stay on. UBSan's checks in CGAL's exact-arithmetic and arrangement templates
# are most of the cost of these three translation units, the slowest of the build (clang-14 -O1,
# PolygonPartition.cpp: 41 s CPU without sanitizers, 57 s with ASan, 76 s with UBSan, 90 s with
# both and the coverage); and its vptr check reports CGAL's in-place lists, which downcast their
# node base to the arrangement's face type inside CGAL's own headers, an idiom of CGAL's.
if(CMAKE_CXX_COMPILER_ID STREQUAL "Clang" AND CMAKE_CXX_FLAGS_DEBUG MATCHES "-fsanitize=[^ ]*undefined")
  target_compile_options(gbt_cgal PRIVATE -fno-sanitize=undefined)
endif()

file(GLOB_RECURSE GBT_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*.cpp)
list(FILTER GBT_SOURCES EXCLUDE REGEX ".*/src/geometry/cgal/.*")
add_library(gbt ${GBT_SOURCES})
add_library(gbt::gbt ALIAS gbt)
target_include_directories(gbt PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
  $<INSTALL_INTERFACE:include>)
target_link_libraries(gbt
  PUBLIC gbt::ompl Eigen3::Eigen Threads::Threads
  PRIVATE gbt_cgal yaml-cpp nlohmann_json::nlohmann_json assimp::assimp fcl)
target_compile_options(gbt PRIVATE -Wall -Wextra -Wpedantic)
gbt_precompile_headers(gbt)

# The study harness of `gbt bench` (apps/bench: the study file, runs.csv and the reports) is a
# library of its own, so that the tests reach its statistics without running studies.
file(GLOB GBT_BENCH_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/apps/bench/*.cpp)
add_library(gbt_study STATIC ${GBT_BENCH_SOURCES})
target_include_directories(gbt_study PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/apps)
target_link_libraries(gbt_study PUBLIC gbt PRIVATE yaml-cpp)
target_compile_options(gbt_study PRIVATE -Wall -Wextra)
gbt_precompile_headers(gbt_study)

file(GLOB GBT_CLI_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/apps/*.cpp)
add_executable(gbt_cli ${GBT_CLI_SOURCES})
set_target_properties(gbt_cli PROPERTIES OUTPUT_NAME gbt)
target_include_directories(gbt_cli PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/apps)
target_link_libraries(gbt_cli PRIVATE gbt gbt_study CLI11::CLI11 yaml-cpp)
target_compile_options(gbt_cli PRIVATE -Wall -Wextra)
gbt_precompile_headers(gbt_cli)

# --- `gbt --version`: version, git revision and dependency versions (generated/GbtBuildInfo.h).
include(GbtBuildInfo)
target_include_directories(gbt_cli PRIVATE ${CMAKE_CURRENT_BINARY_DIR}/generated)

# --- Data files (the bundled scenes, their meshes, the study files) are found relative to the
# executable, never through an absolute path of the build machine: an installed gbt
# (<prefix>/bin/gbt) looks in <prefix>/share/gbt, a gbt in its build tree in the source tree.
# Both paths are relative to the executable's folder.
include(GNUInstallDirs)
set(GBT_INSTALL_DATADIR ${CMAKE_INSTALL_DATADIR}/gbt)
if(IS_ABSOLUTE "${CMAKE_INSTALL_BINDIR}" OR IS_ABSOLUTE "${GBT_INSTALL_DATADIR}")
  file(RELATIVE_PATH GBT_DATA_FROM_INSTALLED_EXE ${CMAKE_INSTALL_FULL_BINDIR} ${CMAKE_INSTALL_FULL_DATADIR}/gbt)
else()
  file(RELATIVE_PATH GBT_DATA_FROM_INSTALLED_EXE /prefix/${CMAKE_INSTALL_BINDIR} /prefix/${GBT_INSTALL_DATADIR})
endif()
if(CMAKE_RUNTIME_OUTPUT_DIRECTORY)
  set(gbt_cli_build_dir ${CMAKE_RUNTIME_OUTPUT_DIRECTORY})
else()
  set(gbt_cli_build_dir ${CMAKE_CURRENT_BINARY_DIR})
endif()
file(RELATIVE_PATH GBT_DATA_FROM_BUILD_EXE ${gbt_cli_build_dir} ${CMAKE_CURRENT_SOURCE_DIR})
target_compile_definitions(gbt_cli PRIVATE GBT_DATA_FROM_INSTALLED_EXE="${GBT_DATA_FROM_INSTALLED_EXE}"
  GBT_DATA_FROM_BUILD_EXE="${GBT_DATA_FROM_BUILD_EXE}")

# --- Installation (README "Using gbt from CMake"): the library, the internal gbt_cgal archive it
# needs at link time (gbt is static by default), the headers, the gbt executable, and a package
# config with an exported gbt::gbt target so that find_package(gbt) works.
include(CMakePackageConfigHelpers)
set(GBT_INSTALL_CMAKEDIR ${CMAKE_INSTALL_LIBDIR}/cmake/gbt)
install(TARGETS gbt gbt_cgal EXPORT gbtTargets
  ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR}
  LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR}
  RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
install(TARGETS gbt_cli RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
install(DIRECTORY include/gbt DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
# The example scenes (default.yaml is what `gbt plan` plans without a scene), the meshes they use
# and the study files keep their relative layout under share/gbt, so that the scenes' mesh paths
# (../../meshes/...) and the studies' scene paths (../scenes/...) resolve there too.
install(DIRECTORY examples/scenes examples/bench DESTINATION ${GBT_INSTALL_DATADIR}/examples FILES_MATCHING
  PATTERN "*.yaml")
install(DIRECTORY meshes DESTINATION ${GBT_INSTALL_DATADIR})
install(DIRECTORY docs/ DESTINATION ${CMAKE_INSTALL_DOCDIR})
install(EXPORT gbtTargets NAMESPACE gbt:: DESTINATION ${GBT_INSTALL_CMAKEDIR})

# The packages that gbtConfig.cmake finds again for the consumer: one entry per imported target
# that gbt or gbt_cgal link (a static library exports its PRIVATE dependencies as $<LINK_ONLY:...>,
# so each must exist in the consumer), as "target=package [find_package arguments]". gbt::ompl is
# recreated by gbtConfig.cmake itself (OMPL 1.5.2 ships no target). Linking a new imported target
# without an entry here stops the configuration below, so the installed package cannot go stale.
set(GBT_EXPORTED_PACKAGES
  "Eigen3::Eigen=Eigen3 3.3 NO_MODULE"
  "Threads::Threads=Threads"
  "yaml-cpp=yaml-cpp"
  "nlohmann_json::nlohmann_json=nlohmann_json 3"
  "assimp::assimp=assimp"
  "CGAL::CGAL=CGAL"
  "fcl=fcl")
set(GBT_CONFIG_PACKAGES "")
set(GBT_CONFIG_DEPENDENCIES "")
foreach(target gbt gbt_cgal)
  get_target_property(links ${target} LINK_LIBRARIES)
  foreach(lib IN LISTS links)
    if(lib STREQUAL "gbt_cgal" OR lib STREQUAL "gbt::ompl" OR NOT TARGET ${lib})
      continue()
    endif()
    set(found "")
    foreach(entry IN LISTS GBT_EXPORTED_PACKAGES)
      string(FIND "${entry}" "=" eq)
      string(SUBSTRING "${entry}" 0 ${eq} name)
      if(name STREQUAL lib)
        math(EXPR eq "${eq} + 1")
        string(SUBSTRING "${entry}" ${eq} -1 found)
      endif()
    endforeach()
    if(found STREQUAL "")
      message(FATAL_ERROR "${target} links the imported target ${lib}: add \"${lib}=<package> [args]\" to "
                          "GBT_EXPORTED_PACKAGES in CMakeLists.txt so that the installed gbtConfig.cmake finds it")
    endif()
    list(APPEND GBT_CONFIG_PACKAGES "${found}")
  endforeach()
endforeach()
list(REMOVE_DUPLICATES GBT_CONFIG_PACKAGES)
foreach(package IN LISTS GBT_CONFIG_PACKAGES)
  string(APPEND GBT_CONFIG_DEPENDENCIES "find_dependency(${package})\n")
endforeach()
configure_package_config_file(cmake/gbtConfig.cmake.in ${CMAKE_CURRENT_BINARY_DIR}/gbtConfig.cmake
  INSTALL_DESTINATION ${GBT_INSTALL_CMAKEDIR})
# 0.x: a new minor version may break the API.
write_basic_package_version_file(${CMAKE_CURRENT_BINARY_DIR}/gbtConfigVersion.cmake
  VERSION ${PROJECT_VERSION} COMPATIBILITY SameMinorVersion)
install(FILES ${CMAKE_CURRENT_BINARY_DIR}/gbtConfig.cmake ${CMAKE_CURRENT_BINARY_DIR}/gbtConfigVersion.cmake
  DESTINATION ${GBT_INSTALL_CMAKEDIR})

if(GBT_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
if(GBT_BUILD_TESTS OR GBT_BUILD_FUZZERS)
  add_subdirectory(fuzz)
endif()
# libFuzzer's coverage instrumentation goes only into the code the fuzz targets run (the library,
# its CGAL part and the fuzz checks), not into the tests and the CLI that share the sanitizer build
# (scripts/sanitizer-build.sh): they compile faster and run without the per-branch callbacks.
if(GBT_BUILD_FUZZERS)
  foreach(target gbt gbt_cgal gbt_fuzz_entry)
    target_compile_options(${target} PRIVATE -fsanitize=fuzzer-no-link)
  endforeach()
endif()
if(GBT_BUILD_BENCHMARKS)
  add_subdirectory(bench)
endif()
if(GBT_BUILD_EXAMPLES)
  add_subdirectory(examples)
endif()
if(GBT_BUILD_PYTHON)
  add_subdirectory(python)
endif()
