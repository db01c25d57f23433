# Provenance for `gbt --version`, captured at configure time into <build>/generated/GbtBuildInfo.h:
# gbt's version, the git revision of the source tree ("unknown" outside a git checkout of it) and
# the versions of the dependency packages found (Debian's OMPL leaves OMPL_VERSION empty in its
# config.h, so the versions come from the CMake packages). The configuration reruns when the
# checked-out commit changes, so the revision follows commits without a manual reconfigure.
set(GBT_GIT_REVISION "unknown")
find_package(Git QUIET)
if(GIT_FOUND)
  execute_process(COMMAND ${GIT_EXECUTABLE} rev-parse --show-toplevel
    WORKING_DIRECTORY ${CMAKE_CURRENT_SOURCE_DIR} RESULT_VARIABLE gbt_git_rc
    OUTPUT_VARIABLE gbt_git_top OUTPUT_STRIP_TRAILING_WHITESPACE ERROR_QUIET)
  # Only a checkout of gbt itself counts, not a parent repository the sources were unpacked in.
  if(gbt_git_rc EQUAL 0)
    get_filename_component(gbt_git_top "${gbt_git_top}" REALPATH)
    get_filename_component(gbt_source_real "${CMAKE_CURRENT_SOURCE_DIR}" REALPATH)
  endif()
  if(gbt_git_rc EQUAL 0 AND gbt_git_top STREQUAL gbt_source_real)
    execute_process(COMMAND ${GIT_EXECUTABLE} describe --always --dirty --abbrev=12
      WORKING_DIRECTORY ${CMAKE_CURRENT_SOURCE_DIR} RESULT_VARIABLE gbt_git_rc
      OUTPUT_VARIABLE gbt_git_describe OUTPUT_STRIP_TRAILING_WHITESPACE ERROR_QUIET)
    if(gbt_git_rc EQUAL 0 AND NOT gbt_git_describe STREQUAL "")
      set(GBT_GIT_REVISION "${gbt_git_describe}")
    endif()
    # Rerun the configuration when HEAD or the branch it names moves (a commit, a checkout).
    execute_process(COMMAND ${GIT_EXECUTABLE} rev-parse --symbolic-full-name HEAD
      WORKING_DIRECTORY ${CMAKE_CURRENT_SOURCE_DIR} OUTPUT_VARIABLE gbt_git_branch
      OUTPUT_STRIP_TRAILING_WHITESPACE ERROR_QUIET)
    foreach(gbt_git_ref HEAD ${gbt_git_branch})
      execute_process(COMMAND ${GIT_EXECUTABLE} rev-parse --path-format=absolute --git-path ${gbt_git_ref}
        WORKING_DIRECTORY ${CMAKE_CURRENT_SOURCE_DIR} OUTPUT_VARIABLE gbt_git_file
        OUTPUT_STRIP_TRAILING_WHITESPACE ERROR_QUIET)
      if(EXISTS "${gbt_git_file}")
        set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS "${gbt_git_file}")
      endif()
    endforeach()
  endif()
endif()

function(gbt_first_version out)
  foreach(candidate IN LISTS ARGN)
    if(NOT "${candidate}" STREQUAL "")
      set(${out} "${candidate}" PARENT_SCOPE)
      return()
    endif()
  endforeach()
  set(${out} "unknown" PARENT_SCOPE)
endfunction()
gbt_first_version(GBT_OMPL_VERSION "${OMPL_VERSION}" "${ompl_VERSION}")
gbt_first_version(GBT_FCL_VERSION "${fcl_VERSION}" "${FCL_VERSION}")
gbt_first_version(GBT_CGAL_VERSION "${CGAL_VERSION}")
gbt_first_version(GBT_ASSIMP_VERSION "${assimp_VERSION}" "${ASSIMP_VERSION}")
gbt_first_version(GBT_EIGEN_VERSION "${Eigen3_VERSION}" "${EIGEN3_VERSION_STRING}")
configure_file(${CMAKE_CURRENT_SOURCE_DIR}/cmake/GbtBuildInfo.h.in ${CMAKE_CURRENT_BINARY_DIR}/generated/GbtBuildInfo.h
  @ONLY)
