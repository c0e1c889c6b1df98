# The source checks, as tests (the ci preset sets RMPC_SOURCE_CHECKS, so CI runs them):
#  - clang_tidy: clang-tidy with the top-level .clang-tidy (warnings are errors) over the
#    project's own .cpp files of RMPC_TIDY_DIRS, through the build's compile_commands.json, two
#    files at a time. A subset: clang-tidy takes about 14 s of CPU per file on the 2-core build
#    machine, so the whole tree (about 150 files) would take over a quarter of an hour; these 25
#    files (about 3 minutes on two idle cores) are the code generator and the solver adapter,
#    which every package and every solve goes through. Widen it with -DRMPC_TIDY_DIRS=...
#  - clang_format: clang-format --dry-run -Werror over the sources (codegen, runtime, bench,
#    tests, examples, tools); the checked-in generated code (generated/, tests' golden files)
#    and the report's third-party libraries are left out.
find_program(RMPC_RUN_CLANG_TIDY NAMES run-clang-tidy-14 run-clang-tidy REQUIRED)
find_program(RMPC_CLANG_TIDY NAMES clang-tidy-14 clang-tidy REQUIRED)
find_program(RMPC_CLANG_FORMAT NAMES clang-format-14 clang-format REQUIRED)
if(NOT CMAKE_EXPORT_COMPILE_COMMANDS)
  message(FATAL_ERROR "RMPC_SOURCE_CHECKS needs CMAKE_EXPORT_COMPILE_COMMANDS=ON (clang-tidy "
                      "reads the compile commands)")
endif()

# The directories (a regular expression's alternatives) whose .cpp files clang_tidy checks.
if(NOT RMPC_TIDY_DIRS)
  set(RMPC_TIDY_DIRS "codegen/src|codegen/nlp|runtime/solver")
endif()
add_test(NAME clang_tidy
         COMMAND ${RMPC_RUN_CLANG_TIDY} -clang-tidy-binary ${RMPC_CLANG_TIDY} -p ${PROJECT_BINARY_DIR}
                 -j 2 -quiet "^${PROJECT_SOURCE_DIR}/(${RMPC_TIDY_DIRS})/.*\\.cpp$"
         WORKING_DIRECTORY ${PROJECT_SOURCE_DIR})
set_tests_properties(clang_tidy PROPERTIES TIMEOUT 900 RUN_SERIAL ON)

add_test(NAME clang_format
         COMMAND ${CMAKE_COMMAND} -DCLANG_FORMAT=${RMPC_CLANG_FORMAT}
                 -DSOURCE_DIR=${PROJECT_SOURCE_DIR} -P ${PROJECT_SOURCE_DIR}/cmake/CheckFormat.cmake)
