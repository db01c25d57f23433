# Precompiled headers (GBT_PRECOMPILED_HEADERS) for the third-party headers that nearly every
# translation unit parses again: the C++ library, Eigen, OMPL (with the Boost it pulls in) and, per
# target, GoogleTest, Google Benchmark or pybind11. Each target precompiles its own header with its
# own flags (compile options and definitions differ between the library, the CLI and the tests), so
# a target's PCH costs one extra compilation. gbt's own headers stay out (they change often and
# would rebuild every unit of a target); so does CGAL: gbt_cgal gets no PCH, its three units keep
# their own flags (-frounding-math, docs/dependencies.md) and spend their time instantiating CGAL's
# templates, which a PCH does not save.
#
# Default ON, except under a compiler launcher such as ccache: ccache refuses to cache a unit
# compiled with a PCH unless its sloppiness settings allow it, and a cached build is faster than a
# precompiled one. A PCH also hides a missing #include of one of these headers; the builds without
# it (ccache, -DGBT_PRECOMPILED_HEADERS=OFF) and the installed-package test (a consumer compiled
# against the installed headers) still see it.
set(gbt_pch_default ON)
if("${CMAKE_CXX_COMPILER_LAUNCHER}$ENV{CMAKE_CXX_COMPILER_LAUNCHER}" MATCHES "ccache")
  set(gbt_pch_default OFF)
endif()
option(GBT_PRECOMPILED_HEADERS "Precompile the heavy third-party headers (Eigen, OMPL, GoogleTest...)"
  ${gbt_pch_default})

# The headers every target of gbt precompiles.
set(GBT_PCH_COMMON
  <algorithm> <cmath> <filesystem> <fstream> <functional> <limits> <map> <memory> <set> <sstream>
  <stdexcept> <string> <vector>
  <Eigen/Dense>
  <ompl/base/OptimizationObjective.h> <ompl/base/Planner.h> <ompl/base/goals/GoalSampleableRegion.h>
  <ompl/control/PathControl.h> <ompl/control/SpaceInformation.h> <ompl/control/StatePropagator.h>
  <ompl/control/spaces/RealVectorControlSpace.h> <ompl/util/Console.h> <ompl/util/RandomNumbers.h>)

# gbt_precompile_headers(<target> [<header>...]): the given headers, then the common ones, as the
# target's PCH, when GBT_PRECOMPILED_HEADERS is on (given first: pybind11's Python.h must precede the
# standard headers).
function(gbt_precompile_headers target)
  if(GBT_PRECOMPILED_HEADERS)
    target_precompile_headers(${target} PRIVATE ${ARGN} ${GBT_PCH_COMMON})
  endif()
endfunction()
