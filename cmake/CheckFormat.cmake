# cmake -DCLANG_FORMAT=<clang-format> -DSOURCE_DIR=<source tree> -P CheckFormat.cmake
# Fails, listing the places, when a hand-written source is not formatted as .clang-format says.
# Generated code (generated/, the tests' golden packages) and third-party code are left out.
file(GLOB_RECURSE sources LIST_DIRECTORIES false RELATIVE ${SOURCE_DIR}
     ${SOURCE_DIR}/codegen/*.cpp ${SOURCE_DIR}/codegen/*.h
     ${SOURCE_DIR}/runtime/*.cpp ${SOURCE_DIR}/runtime/*.h
     ${SOURCE_DIR}/bench/*.cpp ${SOURCE_DIR}/bench/*.h
     ${SOURCE_DIR}/tests/*.cpp ${SOURCE_DIR}/tests/*.h
     ${SOURCE_DIR}/examples/*.cpp ${SOURCE_DIR}/examples/*.h ${SOURCE_DIR}/examples/*.c
     ${SOURCE_DIR}/tools/*.cpp ${SOURCE_DIR}/tools/*.h)
list(FILTER sources EXCLUDE REGEX "(^|/)(generated|golden|node_modules|build)/")
list(LENGTH sources count)
if(count EQUAL 0)
  message(FATAL_ERROR "no sources found under ${SOURCE_DIR}")
endif()
execute_process(COMMAND ${CLANG_FORMAT} --dry-run -Werror ${sources}
                WORKING_DIRECTORY ${SOURCE_DIR} RESULT_VARIABLE result)
if(NOT result EQUAL 0)
  message(FATAL_ERROR "clang-format: the files above are not formatted (clang-format -i fixes them)")
endif()
message(STATUS "clang-format: ${count} files formatted")
