# Finds gbt's Debian-packaged dependencies and wraps the ones that ship no CMake target.
find_package(Eigen3 3.3 REQUIRED NO_MODULE)
find_package(yaml-cpp REQUIRED)
find_package(nlohmann_json 3 REQUIRED)
find_package(CLI11 REQUIRED)
find_package(CGAL REQUIRED)
find_package(Boost 1.71 REQUIRED)
find_package(assimp REQUIRED)
# Debian's libfcl-dev 0.7.0 config exports the target `fcl` (it brings ccd and octomap along).
find_package(fcl 0.7 REQUIRED)

# OMPL 1.5.2's omplConfig.cmake sets variables only (no imported target), and its
# OMPL_LIBRARIES names Boost's filesystem/serialization/system libraries (docs/dependencies.md).
find_package(ompl REQUIRED)
if(NOT TARGET gbt::ompl)
  add_library(gbt::ompl INTERFACE IMPORTED)
  set_target_properties(gbt::ompl PROPERTIES
    INTERFACE_INCLUDE_DIRECTORIES "${OMPL_INCLUDE_DIRS}"
    INTERFACE_LINK_LIBRARIES "${OMPL_LIBRARIES}")
endif()

# FCL 0.7.0 (Debian libfcl-dev) exports the imported target `fcl`; gbt links it PRIVATE and keeps
# it out of the public headers (geometry::CollisionWorld is a pimpl).
find_package(fcl 0.7 REQUIRED)
