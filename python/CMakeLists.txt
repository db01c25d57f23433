# The Python module `gbt` (docs/python.md): the package python/gbt (a thin __init__.py) with the
# compiled extension gbt._gbt. In the build tree the package is assembled in <build>/python/gbt, so
# PYTHONPATH=<build>/python imports it; `cmake --install` puts it into GBT_INSTALL_PYTHONDIR.

# The interpreter: the one given as Python3_EXECUTABLE, else the first python3 on PATH that can
# import numpy (a pyenv or virtualenv interpreter without numpy may come first on PATH; the
# distribution's python3 with python3-numpy is then taken).
if(NOT DEFINED Python3_EXECUTABLE)
  string(REPLACE ":" ";" gbt_path_dirs "$ENV{PATH}")
  foreach(dir IN LISTS gbt_path_dirs)
    if(EXISTS "${dir}/python3")
      execute_process(COMMAND "${dir}/python3" -c "import numpy" RESULT_VARIABLE rc OUTPUT_QUIET ERROR_QUIET)
      if(rc EQUAL 0)
        set(Python3_EXECUTABLE "${dir}/python3")
        break()
      endif()
    endif()
  endforeach()
endif()
find_package(Python3 COMPONENTS Interpreter Development.Module)
if(Python3_FOUND)
  set(PYBIND11_FINDPYTHON ON)
  find_package(pybind11 2.6 CONFIG)
endif()
if(NOT Python3_FOUND OR NOT pybind11_FOUND)
  message(STATUS "gbt: Python module skipped (needs python3-dev and pybind11-dev; GBT_BUILD_PYTHON=OFF hides this)")
  return()
endif()
message(STATUS "gbt: Python module for ${Python3_EXECUTABLE} (Python ${Python3_VERSION}, pybind11 ${pybind11_VERSION})")

# The extension links the static gbt library into a shared object.
set_target_properties(gbt PROPERTIES POSITION_INDEPENDENT_CODE ON)

set(GBT_PYTHON_PACKAGE_DIR ${PROJECT_BINARY_DIR}/python/gbt)
file(GLOB GBT_PYTHON_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*.cpp)
# No link-time optimisation (pybind11 adds it unless CMAKE_INTERPROCEDURAL_OPTIMIZATION is defined):
# the bindings only forward to the library, and an LTO link of them took one to two minutes.
set(CMAKE_INTERPROCEDURAL_OPTIMIZATION OFF)
pybind11_add_module(gbt_python MODULE ${GBT_PYTHON_SOURCES})
target_include_directories(gbt_python PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/src)
target_link_libraries(gbt_python PRIVATE gbt)
target_compile_options(gbt_python PRIVATE -Wall -Wextra)
gbt_precompile_headers(gbt_python <pybind11/pybind11.h> <pybind11/eigen.h> <pybind11/stl.h> <pybind11/stl_bind.h>
  <pybind11/numpy.h>)
set_target_properties(gbt_python PROPERTIES OUTPUT_NAME _gbt LIBRARY_OUTPUT_DIRECTORY ${GBT_PYTHON_PACKAGE_DIR})
target_compile_definitions(gbt_python PRIVATE GBT_VERSION_STRING="${PROJECT_VERSION}")

file(GLOB GBT_PYTHON_FILES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/gbt/*.py)
set(gbt_python_copies "")
foreach(file IN LISTS GBT_PYTHON_FILES)
  get_filename_component(name ${file} NAME)
  add_custom_command(OUTPUT ${GBT_PYTHON_PACKAGE_DIR}/${name}
    COMMAND ${CMAKE_COMMAND} -E copy_if_different ${file} ${GBT_PYTHON_PACKAGE_DIR}/${name}
    DEPENDS ${file} COMMENT "gbt: python/gbt/${name}")
  list(APPEND gbt_python_copies ${GBT_PYTHON_PACKAGE_DIR}/${name})
endforeach()
add_custom_target(gbt_python_files ALL DEPENDS ${gbt_python_copies})
add_dependencies(gbt_python gbt_python_files)

# Installed into <prefix>/lib/python3.X/site-packages (Python's posix_prefix scheme, relative to the
# prefix; add it to PYTHONPATH unless the prefix is one the interpreter already searches).
execute_process(COMMAND ${Python3_EXECUTABLE} -c
  "import sysconfig; print(sysconfig.get_path('platlib', 'posix_prefix', vars={'platbase': '.', 'base': '.'}))"
  OUTPUT_VARIABLE gbt_python_sitedir OUTPUT_STRIP_TRAILING_WHITESPACE)
string(REGEX REPLACE "^\\./" "" gbt_python_sitedir "${gbt_python_sitedir}")
set(GBT_INSTALL_PYTHONDIR ${gbt_python_sitedir} CACHE STRING "Where `cmake --install` puts the Python package gbt (relative to the prefix)")
install(TARGETS gbt_python LIBRARY DESTINATION ${GBT_INSTALL_PYTHONDIR}/gbt)
install(FILES ${GBT_PYTHON_FILES} DESTINATION ${GBT_INSTALL_PYTHONDIR}/gbt)

# pytest suite (tests/python), run by ctest with the build tree's package first on PYTHONPATH.
if(GBT_BUILD_TESTS)
  execute_process(COMMAND ${Python3_EXECUTABLE} -c "import pytest, numpy" RESULT_VARIABLE rc OUTPUT_QUIET ERROR_QUIET)
  if(NOT rc EQUAL 0)
    message(STATUS "gbt: Python tests skipped (${Python3_EXECUTABLE} cannot import pytest and numpy: python3-pytest, python3-numpy)")
    return()
  endif()
  # PythonModule: the API; PythonExamples: the scripts of examples/python/ (they need matplotlib,
  # the test skips without it; apart because starting matplotlib three times takes seconds).
  set(gbt_pytest ${Python3_EXECUTABLE} -m pytest -q -p no:cacheprovider)
  set(gbt_examples_test ${PROJECT_SOURCE_DIR}/tests/python/test_examples.py)
  add_test(NAME PythonModule COMMAND ${gbt_pytest} --ignore=${gbt_examples_test} ${PROJECT_SOURCE_DIR}/tests/python)
  add_test(NAME PythonExamples COMMAND ${gbt_pytest} ${gbt_examples_test})
  # Without matplotlib the module-level skip leaves pytest nothing to run, and pytest exits 5
  # ("no tests collected"): ctest reports that as skipped, not failed.
  set_tests_properties(PythonExamples PROPERTIES SKIP_RETURN_CODE 5)
  set_tests_properties(PythonModule PythonExamples PROPERTIES TIMEOUT 300
    ENVIRONMENT "PYTHONPATH=${PROJECT_BINARY_DIR}/python;GBT_SOURCE_DIR=${PROJECT_SOURCE_DIR};GBT_CLI=$<TARGET_FILE:gbt_cli>;GBT_CACHE_DIR=${PROJECT_BINARY_DIR}/tests/decomposition-cache")
  # The installed package: `cmake --install` into a staging prefix, then import it from there.
  add_test(NAME PythonInstalled
    COMMAND ${CMAKE_COMMAND} -DBUILD_DIR=${PROJECT_BINARY_DIR} -DWORK_DIR=${CMAKE_CURRENT_BINARY_DIR}/install-test
      -DSITEDIR=${GBT_INSTALL_PYTHONDIR} -DPYTHON=${Python3_EXECUTABLE} -DBUILD_TYPE=$<CONFIG>
      -P ${PROJECT_SOURCE_DIR}/tests/python/InstallTest.cmake)
  set_tests_properties(PythonInstalled PROPERTIES TIMEOUT 300)
  # Their seconds in a Release run, so that ctest -j starts them early (cmake/GbtTestCosts.cmake).
  set_tests_properties(PythonExamples PROPERTIES COST 10.5)
  set_tests_properties(PythonModule PROPERTIES COST 5.6)
endif()
