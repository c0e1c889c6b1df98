# rmpc::version: rmpc/version.h, the project's version and the commit it was configured from
# ("unknown" outside a git checkout or without git), for both tools' --version. A new commit
# reconfigures the build, so the commit stays that of the sources built. Build-tree only: the
# header is generated, never installed.
find_package(Git QUIET)
set(RMPC_GIT_COMMIT "unknown")
if(GIT_FOUND)
  execute_process(COMMAND "${GIT_EXECUTABLE}" rev-parse --short=12 HEAD
                  WORKING_DIRECTORY "${PROJECT_SOURCE_DIR}" RESULT_VARIABLE status
                  OUTPUT_VARIABLE commit OUTPUT_STRIP_TRAILING_WHITESPACE ERROR_QUIET)
  if(status EQUAL 0 AND commit)
    set(RMPC_GIT_COMMIT "${commit}")
    # HEAD, and the branch it names, change with each commit and checkout.
    execute_process(COMMAND "${GIT_EXECUTABLE}" symbolic-ref -q HEAD
                    WORKING_DIRECTORY "${PROJECT_SOURCE_DIR}"
                    OUTPUT_VARIABLE branch OUTPUT_STRIP_TRAILING_WHITESPACE ERROR_QUIET)
    foreach(ref HEAD ${branch})
      execute_process(COMMAND "${GIT_EXECUTABLE}" rev-parse --path-format=absolute --git-path ${ref}
                      WORKING_DIRECTORY "${PROJECT_SOURCE_DIR}"
                      OUTPUT_VARIABLE path OUTPUT_STRIP_TRAILING_WHITESPACE ERROR_QUIET)
      if(EXISTS "${path}")
        set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS "${path}")
      endif()
    endforeach()
  endif()
endif()
configure_file("${CMAKE_CURRENT_LIST_DIR}/version.h.in"
               "${PROJECT_BINARY_DIR}/version_include/rmpc/version.h" @ONLY)
add_library(rmpc_version INTERFACE)
add_library(rmpc::version ALIAS rmpc_version)
target_include_directories(rmpc_version INTERFACE "${PROJECT_BINARY_DIR}/version_include")
