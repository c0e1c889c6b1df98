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
  set_tests_properties(${name} PROPERTIES LABELS fuzz TIMEOUT 300)
endfunction()

rmpc_add_fuzzer(arm_config LIBS rmpc::config
                ARGS --corpus ${fuzz_examples}/arms/default-arm.toml)
set(fuzz_scenarios)
foreach(s base-intrusion paper random-through-stations random short)
  list(APPEND fuzz_scenarios --corpus ${fuzz_examples}/scenarios/${s}.toml)
endforeach()
rmpc_add_fuzzer(scenario LIBS rmpc::sim rmpc::config
                ARGS --base-dir ${fuzz_examples}/scenarios ${fuzz_scenarios})
rmpc_add_fuzzer(run_csv LIBS rmpc::sim
                ARGS --corpus ${fuzz_corpus}/rmpc.csv --corpus ${fuzz_corpus}/ssm.csv)
rmpc_add_fuzzer(plan_csv LIBS rmpc::sim
                ARGS --run ${fuzz_corpus}/rmpc.csv --corpus ${fuzz_corpus}/rmpc.plan.csv
                     --corpus ${fuzz_corpus}/ssm.plan.csv)
set_tests_properties(fuzz_run_csv fuzz_plan_csv PROPERTIES FIXTURES_REQUIRED fuzz_corpus)

# The command lines of the real programs, each case a process with its own time limit (longer
# under the sanitizers, whose processes are slower).
set(fuzz_timeout 10)
if(RMPC_SANITIZERS)
  set(fuzz_timeout 40)
endif()
rmpc_add_fuzzer(cli ARGS --rmpc $<TARGET_FILE:rmpc> --codegen $<TARGET_FILE:rmpc-codegen>
                         --scenario ${fuzz_examples}/scenarios/short.toml
                         --arm ${fuzz_examples}/arms/default-arm.toml --run ${fuzz_corpus}/rmpc.csv
                         --timeout ${fuzz_timeout})
add_dependencies(fuzz_cli rmpc rmpc-codegen)
set_tests_properties(fuzz_cli PROPERTIES FIXTURES_REQUIRED fuzz_corpus ENVIRONMENT "${fuzz_cache}")
