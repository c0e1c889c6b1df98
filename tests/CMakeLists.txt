include(RmpcAddTest)

add_library(rmpc_catch_main STATIC catch_main.cpp)
target_link_libraries(rmpc_catch_main PUBLIC Catch2::Catch2 PRIVATE rmpc::compile_options)

# rmpc::test_support (the fixtures in support/) is defined from the top level, see
# support/CMakeLists.txt.

rmpc_add_test(expr_test LIBS rmpc::codegen rmpc::test_support rmpc::limit_malloc)
rmpc_add_test(differentiation_test LIBS rmpc::codegen rmpc::test_support)
rmpc_add_test(function_test LIBS rmpc::codegen rmpc::test_support)
rmpc_add_test(stage_function_test LIBS rmpc::codegen)
rmpc_add_test(output_files_test LIBS rmpc::io)
rmpc_add_test(arm_config_test LIBS rmpc::config)
target_compile_definitions(arm_config_test PRIVATE RMPC_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
target_include_directories(arm_config_test PRIVATE support)  # replace_line.h

# The generated C is compiled during the test by the system C compilers; one that is not found
# is skipped with a warning.
find_program(RMPC_TEST_GCC NAMES gcc gcc-12 DOC "C compiler for code_generator_test")
find_program(RMPC_TEST_CLANG NAMES clang clang-14 DOC "C compiler for code_generator_test")
rmpc_add_test(code_generator_test LIBS rmpc::codegen rmpc::test_support ${CMAKE_DL_LIBS})
target_compile_definitions(code_generator_test PRIVATE
  RMPC_TEST_GCC="$<$<BOOL:${RMPC_TEST_GCC}>:${RMPC_TEST_GCC}>"
  RMPC_TEST_CLANG="$<$<BOOL:${RMPC_TEST_CLANG}>:${RMPC_TEST_CLANG}>")

# The solver packages and the Ipopt runtime (the reference problem).
rmpc_add_test(solver_package_test LIBS rmpc::default_arm_n20 rmpc::solver_test_support rmpc::nlp
                                  rmpc::config rmpc::test_support)
rmpc_add_test(nlp_solver_test LIBS rmpc::default_arm_n20 rmpc::solver_test_support
                              rmpc::test_support)
rmpc_add_test(package_builder_test LIBS rmpc::default_arm_n20 rmpc::builder
                                  rmpc::solver_test_support)
find_package(LAPACK REQUIRED)  # the dense LDL^T the sparse one is tested against
# Against the reference BLAS (LAPACK's) the replaced wrappers stand for.
find_package(Ipopt REQUIRED)
rmpc_add_test(ipopt_blas_test LIBS rmpc::solver Ipopt::Ipopt LAPACK::LAPACK)
rmpc_add_test(sparse_ldl_test LIBS rmpc::default_arm_n20 rmpc::solver_test_support Eigen3::Eigen
                              LAPACK::LAPACK)
foreach(t solver_package_test package_builder_test)
  target_compile_definitions(${t} PRIVATE RMPC_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
endforeach()

# generated/ must be what the generator makes now.
add_test(NAME generated_drift_test
         COMMAND ${CMAKE_COMMAND} -DGENERATOR=$<TARGET_FILE:rmpc-codegen>
                 -DSOURCE_DIR=${PROJECT_SOURCE_DIR} -DWORK_DIR=${CMAKE_CURRENT_BINARY_DIR}/drift
                 -P ${PROJECT_SOURCE_DIR}/cmake/CheckGenerated.cmake)

# codegen/ links and includes nothing of runtime/. The links are read here, at configure time,
# through every target a codegen target links (imported ones are not the project's).
set(codegen_runtime_links)
foreach(codegen_target rmpc_model rmpc_io rmpc_codegen rmpc_nlp rmpc-actuator-codegen)
  set(todo ${codegen_target})
  set(seen)
  while(todo)
    list(POP_FRONT todo t)
    string(REGEX REPLACE "^\\$<LINK_ONLY:(.*)>$" "\\1" t "${t}")
    if(t IN_LIST seen OR NOT TARGET ${t})
      continue()
    endif()
    list(APPEND seen ${t})
    get_target_property(aliased ${t} ALIASED_TARGET)
    if(aliased)
      set(t ${aliased})
    endif()
    get_target_property(imported ${t} IMPORTED)
    if(imported)
      continue()
    endif()
    get_target_property(dir ${t} SOURCE_DIR)
    if(dir MATCHES "^${PROJECT_SOURCE_DIR}/runtime(/|$)")
      list(APPEND codegen_runtime_links "${codegen_target} -> ${t}")
    endif()
    foreach(property LINK_LIBRARIES INTERFACE_LINK_LIBRARIES)
      get_target_property(libraries ${t} ${property})
      if(libraries)
        list(APPEND todo ${libraries})
      endif()
    endforeach()
  endwhile()
endforeach()
add_test(NAME codegen_independent_test
         COMMAND ${CMAKE_COMMAND} -DSOURCE_DIR=${PROJECT_SOURCE_DIR}
                 "-DRUNTIME_LINKS=${codegen_runtime_links}"
                 -P ${PROJECT_SOURCE_DIR}/cmake/CheckCodegenIndependent.cmake)

# The control library: inverse kinematics, the nominal trajectory, Z and the SSM baseline.
foreach(t arm_inverse_kinematics_test nominal_trajectory_test robust_invariant_set_test
          ssm_controller_test measurement_guard_test object_tracker_test
          station_watch_test radial_box_test bearing_bounds_test object_sector_test)
  rmpc_add_test(${t} LIBS rmpc::control rmpc::config)
  target_include_directories(${t} PRIVATE support)  # control_fixtures.h
  target_compile_definitions(${t} PRIVATE RMPC_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
endforeach()
target_link_libraries(ssm_controller_test PRIVATE rmpc::limit_malloc)

# The simulator: scenario files, whole-arm clearance, the sensor model, the closed loop.
foreach(t scenario_test arm_clearance_test sensor_model_test simulator_test run_csv_test)
  rmpc_add_test(${t} LIBS rmpc::sim rmpc::control rmpc::config)
  target_include_directories(${t} PRIVATE support)  # replace_line.h
  target_compile_definitions(${t} PRIVATE RMPC_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
endforeach()

# The safety monitor, against the simulator's exact clearance.
rmpc_add_test(safety_monitor_test LIBS rmpc::safety rmpc::sim)

# The firmware example on an emulated Cortex-M4F (QEMU mps2-an386) against the host; skipped
# (status 77) without arm-none-eabi-gcc, newlib or qemu-system-arm (tools/install-deps.sh).
add_executable(firmware_qemu_test firmware_qemu_test.cpp)
target_link_libraries(firmware_qemu_test PRIVATE rmpc::compile_options)
add_dependencies(firmware_qemu_test firmware-sources)
target_compile_definitions(firmware_qemu_test PRIVATE
  RMPC_FIRMWARE_SOURCE_DIR="${RMPC_FIRMWARE_SOURCE_DIR}"
  RMPC_FIRMWARE_BINARY_DIR="${RMPC_FIRMWARE_BINARY_DIR}"
  RMPC_TEST_GCC="$<$<BOOL:${RMPC_TEST_GCC}>:${RMPC_TEST_GCC}>")
add_test(NAME firmware_qemu_test COMMAND firmware_qemu_test)
set_tests_properties(firmware_qemu_test PROPERTIES SKIP_RETURN_CODE 77 TIMEOUT 600)

# The closed loop: Algorithm 1 with the checked-in package.
rmpc_add_test(rmpc_controller_test LIBS rmpc::default_arm_n20 rmpc::default_arm_whole_n20
                                         rmpc::control rmpc::sim rmpc::limit_malloc)
target_compile_definitions(rmpc_controller_test PRIVATE RMPC_SOURCE_DIR="${PROJECT_SOURCE_DIR}")

# Faults injected into the closed loop, and both controllers' reactions.
rmpc_add_test(fault_injection_test LIBS rmpc::default_arm_whole_n20 rmpc::control rmpc::sim)
target_include_directories(fault_injection_test PRIVATE support)
target_compile_definitions(fault_injection_test PRIVATE RMPC_SOURCE_DIR="${PROJECT_SOURCE_DIR}")

# Blocked stations in the closed loop, for both controllers, and their run file.
rmpc_add_test(blocked_station_test LIBS rmpc::default_arm_whole_n20 rmpc::control rmpc::sim)
target_compile_definitions(blocked_station_test PRIVATE RMPC_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
target_include_directories(blocked_station_test PRIVATE support)  # scratch_dir.h

# The motion models, and the prediction misses of both controllers in the closed loop.
rmpc_add_test(motion_test LIBS rmpc::default_arm_whole_n20 rmpc::control rmpc::sim rmpc::config)
target_compile_definitions(motion_test PRIVATE RMPC_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
target_include_directories(motion_test PRIVATE support)  # file_text.h

# Object tracking in the closed loop: standing objects beside the stations, and the prediction
# misses over seeded batches of every motion model.
rmpc_add_test(tracking_test LIBS rmpc::default_arm_whole_n20 rmpc::control rmpc::sim)
target_compile_definitions(tracking_test PRIVATE RMPC_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
target_include_directories(tracking_test PRIVATE support)  # closed_loop.h

# The horizon-loop form (rmpc-codegen --loop) against the straight-line form, N = 1, 3 and 20,
# for both formulations (whole-arm-rmpc's packages are <name>_whole_n<N>).
foreach(n 1 3 20)
  foreach(formulation paper-rmpc whole-arm-rmpc)
    set(whole)
    if(formulation STREQUAL "whole-arm-rmpc")
      set(whole _whole)
    endif()
    set(forms loop_arm${whole}_n${n})
    if(NOT n EQUAL 20)  # N = 20's straight-line forms are the checked-in packages
      list(APPEND forms arm${whole}_n${n})
    endif()
    foreach(pkg ${forms})
      set(loop)
      if(pkg MATCHES "^loop_")
        set(loop LOOP)
      endif()
      rmpc_add_solver_package(${pkg} CONFIG ${PROJECT_SOURCE_DIR}/examples/arms/default-arm.toml
                              HORIZON ${n} FORMULATION ${formulation} ${loop})
    endforeach()
  endforeach()
endforeach()
rmpc_add_test(loop_package_test LIBS rmpc::default_arm_n20 rmpc::default_arm_whole_n20 arm_n1
              arm_n3 loop_arm_n1 loop_arm_n3 loop_arm_n20 arm_whole_n1 arm_whole_n3
              loop_arm_whole_n1 loop_arm_whole_n3 loop_arm_whole_n20 rmpc::solver_test_support
              rmpc::test_support)

# A 2-stage loop package against tests/golden/loop_arm_n2.c, byte for byte (the command that
# regenerates it is in cmake/CheckGolden.cmake).
add_test(NAME loop_golden_test
         COMMAND ${CMAKE_COMMAND} -DGENERATOR=$<TARGET_FILE:rmpc-codegen>
                 -DSOURCE_DIR=${PROJECT_SOURCE_DIR} -DWORK_DIR=${CMAKE_CURRENT_BINARY_DIR}/golden
                 -P ${PROJECT_SOURCE_DIR}/cmake/CheckGolden.cmake)

# The rmpc command line: usage, bad arguments and input named, a small seeded batch end to end
# (its solver package built at run time into the build tree's cache).
set(rmpc_scenarios ${PROJECT_SOURCE_DIR}/examples/scenarios)
add_test(NAME rmpc_cli_help COMMAND rmpc --help)
add_test(NAME rmpc_cli_unknown_flag COMMAND rmpc simulate --scenario x.toml --bogus 1)
add_test(NAME rmpc_cli_batch_needs_random
         COMMAND rmpc compare --scenario ${rmpc_scenarios}/paper.toml --batch 2)
add_test(NAME rmpc_cli_batch
         COMMAND rmpc compare --scenario ${rmpc_scenarios}/random.toml --batch 2 --seed 3
                 --csv-dir ${CMAKE_CURRENT_BINARY_DIR}/cli_batch)
set_tests_properties(rmpc_cli_help PROPERTIES PASS_REGULAR_EXPRESSION "rmpc compare --scenario FILE --batch K")
set_tests_properties(rmpc_cli_unknown_flag PROPERTIES
  PASS_REGULAR_EXPRESSION "rmpc: unknown argument '--bogus' for simulate")
set_tests_properties(rmpc_cli_batch_needs_random PROPERTIES
  PASS_REGULAR_EXPRESSION "paper.toml: random.count is 0")
set_tests_properties(rmpc_cli_batch PROPERTIES
  PASS_REGULAR_EXPRESSION "batch of 2 scenarios from 'random'.*collisions \\(arm moving\\) +0 in 0"
  ENVIRONMENT "RMPC_CACHE_DIR=${CMAKE_CURRENT_BINARY_DIR}/package_cache" TIMEOUT 600)

# Both command lines' flags within their ranges, and their outputs all or nothing.
rmpc_add_test(cli_test)
target_compile_definitions(cli_test PRIVATE RMPC_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
                                            RMPC_EXPECTED_VERSION="${PROJECT_VERSION}"
                                            RMPC_BINARY="$<TARGET_FILE:rmpc>"
                                            RMPC_CODEGEN_BINARY="$<TARGET_FILE:rmpc-codegen>")
add_dependencies(cli_test rmpc rmpc-codegen)
set_tests_properties(cli_test PROPERTIES TIMEOUT 300
  ENVIRONMENT "RMPC_CACHE_DIR=${CMAKE_CURRENT_BINARY_DIR}/package_cache")

# The Euler model against the continuous truth (CVODE, CVODES), and RK4 in the reference problem.
rmpc_add_test(continuous_validation_test LIBS rmpc::validate rmpc::sim rmpc::config)
rmpc_add_test(paper_rmpc_integrator_test LIBS rmpc::nlp rmpc::config)
foreach(t continuous_validation_test paper_rmpc_integrator_test)
  target_compile_definitions(${t} PRIVATE RMPC_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
endforeach()
# rmpc validate's command line refuses what it cannot use, naming it.
add_test(NAME validate_cli_unknown_flag
         COMMAND rmpc validate --scenario ${rmpc_scenarios}/paper.toml --sweep --bogus)
add_test(NAME validate_cli_missing_run
         COMMAND rmpc validate --scenario ${rmpc_scenarios}/paper.toml --run /nonexistent/run.csv)
add_test(NAME validate_cli_bad_actuator
         COMMAND rmpc validate --scenario ${rmpc_scenarios}/paper.toml --sweep --actuator spring)
add_test(NAME validate_cli_two_sources
         COMMAND rmpc validate --scenario ${rmpc_scenarios}/paper.toml --sweep --controller ssm)
# The tolerances given reach the sweep too, whose defaults differ from a run's.
add_test(NAME validate_cli_sweep_tolerances
         COMMAND rmpc validate --scenario ${rmpc_scenarios}/short.toml --sweep --actuator zoh
                 --rtol 1e-6 --atol 1e-8)
set_tests_properties(validate_cli_sweep_tolerances PROPERTIES
  PASS_REGULAR_EXPRESSION "CVODE BDF rtol 1e-06 atol 1e-08")
set_tests_properties(validate_cli_unknown_flag PROPERTIES
  PASS_REGULAR_EXPRESSION "unknown argument '--bogus' for validate")
set_tests_properties(validate_cli_missing_run PROPERTIES
  PASS_REGULAR_EXPRESSION "/nonexistent/run.csv")
set_tests_properties(validate_cli_bad_actuator PROPERTIES
  PASS_REGULAR_EXPRESSION "--actuator 'spring' must be zoh, lag or second-order")
set_tests_properties(validate_cli_two_sources PROPERTIES
  PASS_REGULAR_EXPRESSION "exactly one of --run FILE, --controller")

# The fuzzers of every parser (tests/fuzz, label fuzz).
add_subdirectory(fuzz)

# The report: runs read back and checked, the page, and `rmpc report`'s bad-input errors.
rmpc_add_test(report_test LIBS rmpc::report rmpc::campaign rmpc::sim rmpc::config)
target_include_directories(report_test PRIVATE support)  # replace_line.h
target_compile_definitions(report_test PRIVATE RMPC_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
                                               RMPC_BINARY="$<TARGET_FILE:rmpc>")
add_dependencies(report_test rmpc)
rmpc_add_test(report_assets_test LIBS rmpc::report)
get_target_property(report_definitions rmpc_report COMPILE_DEFINITIONS)
target_compile_definitions(report_assets_test PRIVATE ${report_definitions})

# The report in headless Chromium: node with playwright-core from report/node_modules and Debian's
# /usr/bin/chromium (tools/install-deps.sh installs all three; the test fails without them).
find_program(RMPC_NODE node REQUIRED DOC "Node.js for the report's browser test")
add_test(NAME report_browser_test
         COMMAND ${RMPC_NODE} ${CMAKE_CURRENT_SOURCE_DIR}/report_browser_test.mjs $<TARGET_FILE:rmpc>
                 ${PROJECT_SOURCE_DIR}/examples/scenarios/short.toml
                 ${CMAKE_CURRENT_BINARY_DIR}/report_browser ${RMPC_REPORT_DIR})
set_tests_properties(report_browser_test PROPERTIES TIMEOUT 120
  ENVIRONMENT "RMPC_CACHE_DIR=${CMAKE_CURRENT_BINARY_DIR}/package_cache")
# The campaign's page (rmpc report --campaign on the CI campaign) in the same browser.
add_test(NAME campaign_browser_test
         COMMAND ${RMPC_NODE} ${CMAKE_CURRENT_SOURCE_DIR}/campaign_browser_test.mjs $<TARGET_FILE:rmpc>
                 ${PROJECT_SOURCE_DIR}/examples/campaigns/ci.toml
                 ${CMAKE_CURRENT_BINARY_DIR}/campaign_browser ${RMPC_REPORT_DIR})
set_tests_properties(campaign_browser_test PROPERTIES TIMEOUT 180
  ENVIRONMENT "RMPC_CACHE_DIR=${CMAKE_CURRENT_BINARY_DIR}/package_cache")

# Campaigns: the spec's errors, the families, the statistics, 1 against 2 workers, a run of the
# real program killed and resumed, and the same rows on 2 MPI ranks (when MPI is found) and
# under a competing load.
find_package(SQLite3 REQUIRED)
rmpc_add_test(campaign_test LIBS rmpc::campaign rmpc::report rmpc::sim rmpc::control rmpc::config
                            SQLite::SQLite3 fmt::fmt)
target_compile_definitions(campaign_test PRIVATE RMPC_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
                                                 RMPC_BINARY="$<TARGET_FILE:rmpc>")
if(MPI_C_FOUND AND MPIEXEC_EXECUTABLE)
  target_compile_definitions(campaign_test PRIVATE RMPC_MPIEXEC="${MPIEXEC_EXECUTABLE}")
endif()
add_dependencies(campaign_test rmpc)
set_tests_properties(campaign_test PROPERTIES TIMEOUT 300
  ENVIRONMENT "RMPC_CACHE_DIR=${CMAKE_CURRENT_BINARY_DIR}/package_cache")

# The tests that write files take their folders from support/scratch_dir.h.
foreach(t output_files_test arm_config_test cli_test continuous_validation_test report_test
          campaign_test scenario_test simulator_test run_csv_test)
  target_include_directories(${t} PRIVATE support)
endforeach()

# rmpc as a user's project gets it (label install): examples/consumer, its own CMake project,
# generates its arm's package and solves it against this build installed into a staging prefix
# (and its rmpc.pc), against the source tree by add_subdirectory, and against the .deb unpacked
# into a throwaway root. They install what the build has made: run them after building it all.
find_program(RMPC_CCACHE_FOR_CONSUMER ccache)
option(RMPC_TEST_SUBDIRECTORY_BUILD
       "consumer_subdirectory_test builds and runs the consumer too (compiles rmpc's libraries anew)"
       OFF)
foreach(mode install subdirectory deb)
  add_test(NAME consumer_${mode}_test
           COMMAND ${CMAKE_COMMAND} -DMODE=${mode} -DSOURCE_DIR=${PROJECT_SOURCE_DIR}
                   -DBUILD_DIR=${PROJECT_BINARY_DIR} -DWORK_DIR=${CMAKE_CURRENT_BINARY_DIR}/consumer_${mode}
                   -DCC=${CMAKE_C_COMPILER} -DCXX=${CMAKE_CXX_COMPILER}
                   -DLAUNCHER=${RMPC_CCACHE_FOR_CONSUMER} -DFULL=${RMPC_TEST_SUBDIRECTORY_BUILD}
                   -P ${PROJECT_SOURCE_DIR}/cmake/CheckConsumer.cmake)
  set(solved "cold solve: Solve_Succeeded.*u_0 = \\[.*warm solve: Solve_Succeeded.*u_0 = \\[")
  if(mode STREQUAL "subdirectory" AND NOT RMPC_TEST_SUBDIRECTORY_BUILD)
    set(solved "subdirectory: rmpc's libraries and rmpc-codegen")
  endif()
  set_tests_properties(consumer_${mode}_test PROPERTIES LABELS install TIMEOUT 900
    RESOURCE_LOCK rmpc_install PASS_REGULAR_EXPRESSION "${solved}")
endforeach()

# The README's snippets (examples/snippets/), compiled and run, and the README's copies of them
# checked against the files.
rmpc_add_solver_package(my_arm_pkg CONFIG ${PROJECT_SOURCE_DIR}/examples/arms/default-arm.toml
                        HORIZON 10 NAME my_arm)
add_executable(snippet_write_model ${PROJECT_SOURCE_DIR}/examples/snippets/write_model.cpp)
target_link_libraries(snippet_write_model PRIVATE rmpc::codegen rmpc::compile_options)
add_executable(snippet_solve ${PROJECT_SOURCE_DIR}/examples/snippets/solve.cpp)
target_link_libraries(snippet_solve PRIVATE my_arm_pkg rmpc::solver rmpc::compile_options)
add_test(NAME snippet_write_model_test
         COMMAND snippet_write_model ${CMAKE_CURRENT_BINARY_DIR}/snippet_write_model_out)
add_test(NAME snippet_solve_test COMMAND snippet_solve)
set_tests_properties(snippet_solve_test PROPERTIES
  PASS_REGULAR_EXPRESSION "cold: Solve_Succeeded, u_0 = .*warm: Solve_Succeeded")
add_test(NAME readme_snippets_test
         COMMAND ${CMAKE_COMMAND} -DSOURCE_DIR=${PROJECT_SOURCE_DIR}
                 -P ${PROJECT_SOURCE_DIR}/cmake/CheckSnippets.cmake)
set_tests_properties(readme_snippets_test PROPERTIES SKIP_REGULAR_EXPRESSION "SKIPPED:")
