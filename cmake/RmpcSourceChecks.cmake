# The source checks, as tests (the ci preset sets RMPC_SOURCE_CHECKS, so CI runs them):
#  - clang_tidy: clang-tidy with the top-level .clang-tidy (warnings are errors) over the
#    project's own .cpp files of RMPC_TIDY_DIRS, with the flags of the build's
#    compile_commands.json, checked as one translation unit per directory (cmake/TidyUnits.cmake
#    says why and how), two units at a time: the production code (all but tests/; narrow it
#    with -DRMPC_TIDY_DIRS=...), and clang_tidy_tests the tests (fifty units, each parsing
#    Catch2).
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

# The directories (a regular expression's alternatives) whose .cpp files clang_tidy checks;
# clang_tidy_tests checks tests/ apart, so that each stays well inside its timeout.
if(NOT RMPC_TIDY_DIRS)
  set(RMPC_TIDY_DIRS "codegen|runtime|bench|tools|examples")
endif()
foreach(check clang_tidy clang_tidy_tests)
  set(dirs ${RMPC_TIDY_DIRS})
  if(check STREQUAL "clang_tidy_tests")
    set(dirs tests)
  endif()
  add_test(NAME ${check}
           COMMAND ${CMAKE_COMMAND} -DBUILD_DIR=${PROJECT_BINARY_DIR} -DSOURCE_DIR=${PROJECT_SOURCE_DIR}
                   -DDIRS=${dirs} -DOUT_DIR=${PROJECT_BINARY_DIR}/${check}
                   -DRUN_CLANG_TIDY=${RMPC_RUN_CLANG_TIDY} -DCLANG_TIDY=${RMPC_CLANG_TIDY}
                   -P ${PROJECT_SOURCE_DIR}/cmake/TidyUnits.cmake
           WORKING_DIRECTORY ${PROJECT_SOURCE_DIR})
  set_tests_properties(${check} PROPERTIES TIMEOUT 900 RUN_SERIAL ON)
endforeach()

add_test(NAME clang_format
         COMMAND ${CMAKE_COMMAND} -DCLANG_FORMAT=${RMPC_CLANG_FORMAT}
                 -DSOURCE_DIR=${PROJECT_SOURCE_DIR} -P ${PROJECT_SOURCE_DIR}/cmake/CheckFormat.cmake)
