# rmpc_add_test(<name> [SOURCES ...] [LIBS ...]): one Catch2 program per test file
# (<name>.cpp by default), registered with CTest.
function(rmpc_add_test name)
  cmake_parse_arguments(ARG "" "" "SOURCES;LIBS" ${ARGN})
  if(NOT ARG_SOURCES)
    set(ARG_SOURCES ${name}.cpp)
  endif()
  add_executable(${name} ${ARG_SOURCES})
  target_link_libraries(${name} PRIVATE rmpc_catch_main ${ARG_LIBS} rmpc::compile_options)
  add_test(NAME ${name} COMMAND ${name})
endfunction()
