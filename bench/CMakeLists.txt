# codegen_benchmark: scaling of differentiation and emission with the MPC horizon.
add_executable(codegen_benchmark codegen_benchmark.cpp)
target_link_libraries(codegen_benchmark
  PRIVATE rmpc::codegen rmpc::nlp rmpc::config rmpc::test_support fmt::fmt rmpc::compile_options)
target_compile_definitions(codegen_benchmark
  PRIVATE RMPC_DEFAULT_ARM="${PROJECT_SOURCE_DIR}/examples/arms/default-arm.toml")

# solver_benchmark: the reference problem over the generated packages, N = 10, 20, 40, 80, 160.
# N = 20 is the checked-in package; the others are generated at build time from the same arm.
foreach(n 10 40 80 160)
  rmpc_add_solver_package(default_arm_n${n} CONFIG ${PROJECT_SOURCE_DIR}/examples/arms/default-arm.toml
                          HORIZON ${n})
endforeach()
add_executable(solver_benchmark solver_benchmark.cpp)
target_link_libraries(solver_benchmark PRIVATE rmpc::solver rmpc::default_arm_n20 default_arm_n10
                                               default_arm_n40 default_arm_n80 default_arm_n160 fmt::fmt
                                               rmpc::nlp rmpc::config rmpc::solver_test_support
                                               rmpc::allocator rmpc::compile_options)
# The operations per callback, from the generator itself, for the default arm.
target_compile_definitions(solver_benchmark
  PRIVATE RMPC_DEFAULT_ARM="${PROJECT_SOURCE_DIR}/examples/arms/default-arm.toml")

# closed_loop_benchmark: the RMPC's solve times and iterations in the closed loop, on the paper's
# case and a seeded batch, as rmpc simulate runs them (with the command line's libraries).
if(TARGET rmpc::campaign)
  add_executable(closed_loop_benchmark closed_loop_benchmark.cpp)
  target_link_libraries(closed_loop_benchmark
    PRIVATE rmpc::campaign rmpc::builder rmpc::sim fmt::fmt rmpc::allocator rmpc::compile_options)
  target_compile_definitions(closed_loop_benchmark
    PRIVATE RMPC_SCENARIOS="${PROJECT_SOURCE_DIR}/examples/scenarios")
endif()
