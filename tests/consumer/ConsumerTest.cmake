# ctest driver (cmake -P) for the installed-package test: installs the gbt build tree into a
# staging prefix, configures and builds examples/consumer against it with find_package(gbt)
# (CMAKE_PREFIX_PATH = the prefix only), and runs the consumer on a scene; checks that the data
# files are installed and that the installed gbt finds its default scene.
# Variables: BUILD_DIR, SOURCE_DIR, WORK_DIR, CXX_COMPILER, BUILD_TYPE, SCENE, ITERATIONS and
# optionally LAUNCHER (compiler launcher, e.g. ccache).
foreach(var BUILD_DIR SOURCE_DIR WORK_DIR CXX_COMPILER SCENE ITERATIONS)
  if(NOT DEFINED ${var})
    message(FATAL_ERROR "ConsumerTest.cmake: ${var} is not set")
  endif()
endforeach()

function(run step)
  execute_process(COMMAND ${ARGN} RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
  if(NOT rc EQUAL 0)
    message(FATAL_ERROR "${step} failed (${rc}):\n${out}\n${err}")
  endif()
  set(last_output "${out}" PARENT_SCOPE)
endfunction()

set(prefix ${WORK_DIR}/prefix)
set(consumer ${WORK_DIR}/build)
file(REMOVE_RECURSE ${prefix} ${consumer})

set(config_args "")
if(BUILD_TYPE)
  set(config_args --config ${BUILD_TYPE})
endif()
run("install" ${CMAKE_COMMAND} --install ${BUILD_DIR} --prefix ${prefix} ${config_args})
foreach(file lib/cmake/gbt/gbtConfig.cmake lib/cmake/gbt/gbtConfigVersion.cmake include/gbt/io/Scene.h bin/gbt
    share/gbt/examples/scenes/default.yaml share/gbt/examples/bench/quick.yaml share/gbt/meshes/l_building.obj
    share/doc/gbt/scene-format.md share/doc/gbt/plan.schema.json)
  if(NOT EXISTS ${prefix}/${file})
    message(FATAL_ERROR "the install is missing ${file}")
  endif()
endforeach()

# The installed gbt: --version, and `gbt plan` without a scene plans the installed default scene
# (found relative to the executable, run from a folder that holds no scene). Solving is not
# required (a loaded machine may need longer than the time given): exit 0 or 3, the scene found.
set(cli_dir ${WORK_DIR}/cli)
file(REMOVE_RECURSE ${cli_dir})
file(MAKE_DIRECTORY ${cli_dir})
run("gbt --version" ${prefix}/bin/gbt --version)
if(NOT last_output MATCHES "^gbt [0-9]+\\.[0-9]+\\.[0-9]+ \\(git [^,]+, [A-Za-z]*\\)\nbuilt with OMPL [0-9.]+, FCL [0-9.]+, CGAL [0-9.]+")
  message(FATAL_ERROR "unexpected gbt --version output: ${last_output}")
endif()
execute_process(COMMAND ${prefix}/bin/gbt plan --time 2 -q --out plan.json --svg plan.svg
  WORKING_DIRECTORY ${cli_dir} RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
if(NOT (rc EQUAL 0 OR rc EQUAL 3) OR NOT err MATCHES "planning 'default'" OR NOT EXISTS ${cli_dir}/plan.json)
  message(FATAL_ERROR "the installed gbt did not plan its default scene (${rc}):\n${out}\n${err}")
endif()
file(READ ${cli_dir}/plan.json plan_text)
if(NOT plan_text MATCHES "\"format_version\": 2")
  message(FATAL_ERROR "the installed gbt wrote a plan without format_version:\n${plan_text}")
endif()

set(configure_args -S ${SOURCE_DIR}/examples/consumer -B ${consumer} -DCMAKE_PREFIX_PATH=${prefix}
    -DCMAKE_CXX_COMPILER=${CXX_COMPILER} -DCMAKE_FIND_USE_PACKAGE_REGISTRY=OFF)
if(BUILD_TYPE)
  list(APPEND configure_args -DCMAKE_BUILD_TYPE=${BUILD_TYPE})
endif()
if(LAUNCHER)
  list(APPEND configure_args -DCMAKE_CXX_COMPILER_LAUNCHER=${LAUNCHER})
endif()
run("configure the consumer" ${CMAKE_COMMAND} ${configure_args})
# The consumer must have found the staged package, not another gbt.
file(STRINGS ${consumer}/CMakeCache.txt gbt_dir REGEX "^gbt_DIR:")
if(NOT gbt_dir MATCHES "${prefix}/")
  message(FATAL_ERROR "the consumer found gbt elsewhere: ${gbt_dir}")
endif()
run("build the consumer" ${CMAKE_COMMAND} --build ${consumer} -j1 ${config_args})

find_program(consumer_exe gbt_consumer PATHS ${consumer} ${consumer}/${BUILD_TYPE} NO_DEFAULT_PATH)
if(NOT consumer_exe)
  message(FATAL_ERROR "the consumer build produced no gbt_consumer in ${consumer}")
endif()
run("run the consumer" ${consumer_exe} ${SCENE} ${ITERATIONS})
message(STATUS "${last_output}")
if(NOT last_output MATCHES "solved, cost [0-9.]+")
  message(FATAL_ERROR "unexpected consumer output: ${last_output}")
endif()
