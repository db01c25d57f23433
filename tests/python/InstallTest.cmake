# ctest driver (cmake -P) of PythonInstalled: `cmake --install` of the build tree into a staging
# prefix puts the package gbt into <prefix>/<SITEDIR>, and the interpreter imports it from there.
# Variables: BUILD_DIR, WORK_DIR, SITEDIR (relative to the prefix), PYTHON, BUILD_TYPE (optional).
foreach(var BUILD_DIR WORK_DIR SITEDIR PYTHON)
  if(NOT DEFINED ${var})
    message(FATAL_ERROR "InstallTest.cmake: ${var} is not set")
  endif()
endforeach()
set(prefix ${WORK_DIR}/prefix)
file(REMOVE_RECURSE ${prefix})
file(MAKE_DIRECTORY ${WORK_DIR})
set(config_args "")
if(BUILD_TYPE)
  set(config_args --config ${BUILD_TYPE})
endif()
execute_process(COMMAND ${CMAKE_COMMAND} --install ${BUILD_DIR} --prefix ${prefix} ${config_args}
  RESULT_VARIABLE rc OUTPUT_QUIET ERROR_VARIABLE err)
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "install failed (${rc}):\n${err}")
endif()
if(NOT EXISTS ${prefix}/${SITEDIR}/gbt/__init__.py)
  message(FATAL_ERROR "not installed: ${prefix}/${SITEDIR}/gbt/__init__.py")
endif()
execute_process(COMMAND ${CMAKE_COMMAND} -E env PYTHONPATH=${prefix}/${SITEDIR}
  ${PYTHON} -c "import gbt, os; print(os.path.dirname(gbt._gbt.__file__)); gbt.Scene()"
  WORKING_DIRECTORY ${WORK_DIR} RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err
  OUTPUT_STRIP_TRAILING_WHITESPACE)
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "import gbt from ${prefix}/${SITEDIR} failed (${rc}):\n${err}")
endif()
file(REAL_PATH "${prefix}/${SITEDIR}/gbt" expected)
file(REAL_PATH "${out}" got)
if(NOT got STREQUAL expected)
  message(FATAL_ERROR "gbt was imported from ${got}, not from the installed ${expected}")
endif()
message(STATUS "gbt imported from ${got}")
