# Builds and runs examples/consumer against rmpc the way a user's project would, and prints the
# consumer's output (CTest matches it).
#   MODE install:   cmake --install BUILD_DIR into a staging prefix, then find_package(rmpc) there;
#                   also pkg-config's view of that prefix (rmpc.pc).
#   MODE subdirectory: add_subdirectory of SOURCE_DIR: configured, and checked to bring the
#                   libraries and rmpc-codegen but no tests, benchmarks, firmware or rmpc; built
#                   and run too with -DFULL=ON (rmpc's libraries compiled anew: minutes).
#   MODE deb:       cpack -G DEB in BUILD_DIR, the .deb unpacked into a throwaway root, then
#                   find_package(rmpc) in <root>/usr.
# Usage: cmake -DMODE=<mode> -DSOURCE_DIR=<repo> -DBUILD_DIR=<build> -DWORK_DIR=<scratch>
#              -DCC=<c compiler> -DCXX=<c++ compiler> [-DLAUNCHER=<ccache>] -P CheckConsumer.cmake
function(run)
  execute_process(COMMAND ${ARGN} RESULT_VARIABLE status OUTPUT_VARIABLE out ERROR_VARIABLE out)
  if(NOT status EQUAL 0)
    list(JOIN ARGN " " command)
    message(FATAL_ERROR "${command} failed (${status}):\n${out}")
  endif()
  set(out "${out}" PARENT_SCOPE)
endfunction()

file(REMOVE_RECURSE "${WORK_DIR}")
set(consumer_flags -DCMAKE_BUILD_TYPE=Release -DCMAKE_C_COMPILER=${CC} -DCMAKE_CXX_COMPILER=${CXX})
if(LAUNCHER)
  list(APPEND consumer_flags -DCMAKE_C_COMPILER_LAUNCHER=${LAUNCHER}
                             -DCMAKE_CXX_COMPILER_LAUNCHER=${LAUNCHER})
endif()

if(MODE STREQUAL "install")
  set(prefix "${WORK_DIR}/prefix")
  run(${CMAKE_COMMAND} --install "${BUILD_DIR}" --prefix "${prefix}")
  list(APPEND consumer_flags "-DCMAKE_PREFIX_PATH=${prefix}")
  # pkg-config users: the headers and the solver's libraries, from wherever the prefix is.
  find_program(PKG_CONFIG pkg-config REQUIRED)
  set(ENV{PKG_CONFIG_PATH} "${prefix}/lib/pkgconfig")
  run(${PKG_CONFIG} --cflags --libs rmpc)
  string(REGEX MATCH "-I([^ ]*/include) " include "${out}")
  if(NOT EXISTS "${CMAKE_MATCH_1}/rmpc/solver/nlp_solver.h" OR NOT out MATCHES "-lrmpc_solver")
    message(FATAL_ERROR "pkg-config --cflags --libs rmpc: ${out}")
  endif()
  message(STATUS "pkg-config rmpc: ${out}")
elseif(MODE STREQUAL "subdirectory")
  list(APPEND consumer_flags "-DRMPC_SOURCE_DIR=${SOURCE_DIR}")
elseif(MODE STREQUAL "deb")
  # Uncompressed: the test is of the contents, and gzip over the static libraries is slow.
  run(${CMAKE_CPACK_COMMAND} -G DEB --config "${BUILD_DIR}/CPackConfig.cmake" -B "${WORK_DIR}/deb"
      -D CPACK_DEBIAN_COMPRESSION_TYPE=none)
  file(GLOB deb "${WORK_DIR}/deb/rmpc_*.deb")
  run(dpkg-deb -f "${deb}" Depends)
  foreach(package coinor-libipopt1v5 libfmt9 libtomlplusplus3 libamd2 "gcc | c-compiler")
    string(FIND "${out}" "${package}" at)
    if(at EQUAL -1)
      message(FATAL_ERROR "the .deb's Depends has no ${package}: ${out}")
    endif()
  endforeach()
  message(STATUS "Depends: ${out}")
  # Whether apt resolves them on this machine (Debian 12), without installing anything.
  find_program(APT_GET apt-get)
  if(APT_GET)
    run(${APT_GET} install --simulate --no-install-recommends "${deb}")
    if(NOT out MATCHES "Inst rmpc |rmpc is already the newest")
      message(FATAL_ERROR "apt-get install --simulate ${deb}:\n${out}")
    endif()
  endif()
  run(dpkg-deb -x "${deb}" "${WORK_DIR}/root")
  list(APPEND consumer_flags "-DCMAKE_PREFIX_PATH=${WORK_DIR}/root/usr")
else()
  message(FATAL_ERROR "MODE must be install, subdirectory or deb, not '${MODE}'")
endif()

run(${CMAKE_COMMAND} -S "${SOURCE_DIR}/examples/consumer" -B "${WORK_DIR}/consumer"
    ${consumer_flags})
if(MODE STREQUAL "subdirectory")
  run(${CMAKE_COMMAND} --build "${WORK_DIR}/consumer" --target help)
  foreach(target rmpc-codegen rmpc_solver rmpc_nlp)
    if(NOT out MATCHES "\\.\\.\\. ${target}\n")
      message(FATAL_ERROR "add_subdirectory of rmpc brings no ${target}:\n${out}")
    endif()
  endforeach()
  foreach(target cli_test solver_benchmark firmware-sources rmpc rmpc_validate)
    if(out MATCHES "\\.\\.\\. ${target}\n")
      message(FATAL_ERROR "add_subdirectory of rmpc brings ${target}, which a consumer should not "
                          "need to configure")
    endif()
  endforeach()
  message("subdirectory: rmpc's libraries and rmpc-codegen, no tests, benchmarks or tools")
  if(NOT FULL)
    return()
  endif()
endif()
run(${CMAKE_COMMAND} --build "${WORK_DIR}/consumer" -j2)
run("${WORK_DIR}/consumer/consumer")
message("${out}")
