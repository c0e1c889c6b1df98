# The fuzzers: seeded, bounded mutation of every parser's input (arm and scenario files, run and
# plan files, the command lines of rmpc and rmpc-codegen). Each replays its regressions/<parser>/
# files (each must be refused cleanly), then runs mutated cases from a fixed seed for a time
# budget ($RMPC_FUZZ_BUDGET seconds, or --budget), and fails on a crash, sanitizer report, hang,
# undocumented exception, error that does not name the file, or accepted impossible input.
find_package(Threads REQUIRED)

add_library(rmpc_fuzz_driver STATIC fuzz_driver.cpp mutator.cpp plausibility_check.cpp)
target_include_directories(rmpc_fuzz_driver PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(rmpc_fuzz_driver PUBLIC Threads::Threads rmpc::sim rmpc::config
                                       PRIVATE rmpc::compile_options)

set(fuzz_examples ${PROJECT_SOURCE_DIR}/examples)
set(fuzz_regressions ${CMAKE_CURRENT_SOURCE_DIR}/regressions)
set(fuzz_corpus ${CMAKE_CURRENT_BINARY_DIR}/corpus)  # the runs made by the fuzz_corpus tests
file(MAKE_DIRECTORY ${fuzz_corpus})
set(fuzz_cache "RMPC_CACHE_DIR=${PROJECT_BINARY_DIR}/tests/package_cache")
# Under AddressSanitizer an allocation too large fails as in a release build (std::bad_alloc, an
# error the fuzzers report) rather than by aborting the fuzzer; a sanitizer report aborts, so
# that the fuzzer names the case.
set(fuzz_env ${fuzz_cache})
if(RMPC_SANITIZERS MATCHES "address")
  list(APPEND fuzz_env
       "ASAN_OPTIONS=detect_leaks=1:abort_on_error=1:allocator_may_return_null=1"
       "UBSAN_OPTIONS=print_stacktrace=1:halt_on_error=1:abort_on_error=1")
endif()

# The run and plan files of examples/scenarios/short.toml for both controllers, made by the real
# rmpc before the fuzzers that read them.
foreach(controller rmpc ssm)
  add_test(NAME fuzz_corpus_${controller}
           COMMAND rmpc simulate --scenario ${fuzz_examples}/scenarios/short.toml
                   --controller ${controller} --csv ${fuzz_corpus}/${controller}.csv)
  set_tests_properties(fuzz_corpus_${controller} PROPERTIES FIXTURES_SETUP fuzz_corpus
                       LABELS fuzz ENVIRONMENT "${fuzz_cache}" TIMEOUT 600)
endforeach()
set_tests_properties(fuzz_corpus_ssm PROPERTIES DEPENDS fuzz_corpus_rmpc)
# And a run with faults injected, for its events file.
add_test(NAME fuzz_corpus_faults
         COMMAND rmpc simulate --scenario ${fuzz_examples}/scenarios/faults.toml --controller ssm
                 --csv ${fuzz_corpus}/faults.csv)
set_tests_properties(fuzz_corpus_faults PROPERTIES FIXTURES_SETUP fuzz_corpus LABELS fuzz
                     ENVIRONMENT "${fuzz_cache}" TIMEOUT 600 DEPENDS fuzz_corpus_ssm)

# rmpc_add_fuzzer(<parser> LIBS ... ARGS ...): the program fuzz_<parser> (fuzz_<parser>.cpp) and
# its CTest test, which replays regressions/<parser>/.
function(rmpc_add_fuzzer parser)
  cmake_parse_arguments(ARG "" "" "LIBS;ARGS" ${ARGN})
  set(name fuzz_${parser})
  add_executable(${name} ${name}.cpp)
  target_link_libraries(${name} PRIVATE rmpc_fuzz_driver ${ARG_LIBS} rmpc::compile_options)
  add_test(NAME ${name}
           COMMAND ${name} --regressions ${fuzz_regressions}/${parser}
                   --findings ${CMAKE_CURRENT_BINARY_DIR}/findings ${ARG_ARGS})
  set_tests_properties(${name} PROPERTIES LABELS fuzz TIMEOUT 300 ENVIRONMENT "${fuzz_env}")
endfunction()

rmpc_add_fuzzer(arm_config LIBS rmpc::config
                ARGS --corpus ${fuzz_examples}/arms/default-arm.toml)
set(fuzz_scenarios)
foreach(s base-intrusion faults paper random-through-stations random short)
  list(APPEND fuzz_scenarios --corpus ${fuzz_examples}/scenarios/${s}.toml)
endforeach()
rmpc_add_fuzzer(scenario LIBS rmpc::sim rmpc::config
                ARGS --base-dir ${fuzz_examples}/scenarios ${fuzz_scenarios})
rmpc_add_fuzzer(run_csv LIBS rmpc::sim
                ARGS --corpus ${fuzz_corpus}/rmpc.csv --corpus ${fuzz_corpus}/ssm.csv)
rmpc_add_fuzzer(plan_csv LIBS rmpc::sim
                ARGS --run ${fuzz_corpus}/rmpc.csv --corpus ${fuzz_corpus}/rmpc.plan.csv
                     --corpus ${fuzz_corpus}/ssm.plan.csv)
rmpc_add_fuzzer(events_csv LIBS rmpc::sim
                ARGS --run ${fuzz_corpus}/faults.csv --corpus ${fuzz_corpus}/faults.events.csv
                     --corpus ${fuzz_corpus}/ssm.events.csv)
set_tests_properties(fuzz_run_csv fuzz_plan_csv fuzz_events_csv PROPERTIES
                     FIXTURES_REQUIRED fuzz_corpus)

# The command lines of the real programs, each case a process with its own time limit (a
# regression file's is shorter: once fixed, it is refused up front), longer under the
# sanitizers, whose processes are slower; and fewer cases there.
set(fuzz_cli_limits --timeout 10 --regression-timeout 5 --cases 400)
if(RMPC_SANITIZERS)
  set(fuzz_cli_limits --timeout 20 --regression-timeout 8 --cases 40 --default-budget 15)
endif()
rmpc_add_fuzzer(cli ARGS --rmpc $<TARGET_FILE:rmpc> --codegen $<TARGET_FILE:rmpc-codegen>
                         --scenario ${fuzz_examples}/scenarios/short.toml
                         --arm ${fuzz_examples}/arms/default-arm.toml --run ${fuzz_corpus}/rmpc.csv
                         ${fuzz_cli_limits})
add_dependencies(fuzz_cli rmpc rmpc-codegen)
set_tests_properties(fuzz_cli PROPERTIES FIXTURES_REQUIRED fuzz_corpus)

# libFuzzer targets of the in-process parsers (libfuzz_<parser>), for long runs by hand; Clang
# only. The whole project is then built with libFuzzer's coverage, the parsers being in the
# libraries. The same check of each input as the fuzz tests; an input that fails aborts, which
# libFuzzer reports with the input saved.
option(RMPC_LIBFUZZER "Build the libFuzzer targets libfuzz_<parser> (needs Clang)" OFF)
if(RMPC_LIBFUZZER)
  if(NOT CMAKE_CXX_COMPILER_ID STREQUAL "Clang")
    message(FATAL_ERROR "RMPC_LIBFUZZER needs Clang: configure with CC=clang CXX=clang++")
  endif()
  target_compile_options(rmpc_compile_options INTERFACE -fsanitize=fuzzer-no-link)
  foreach(parser arm_config scenario run_csv plan_csv events_csv)
    add_executable(libfuzz_${parser} fuzz_${parser}.cpp)
    target_compile_definitions(libfuzz_${parser} PRIVATE RMPC_LIBFUZZER_TARGET)
    target_link_libraries(libfuzz_${parser} PRIVATE rmpc_fuzz_driver rmpc::sim rmpc::config
                                                     rmpc::compile_options)
    target_link_options(libfuzz_${parser} PRIVATE -fsanitize=fuzzer)
  endforeach()
endif()
