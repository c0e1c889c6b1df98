# codegen_benchmark: scaling of differentiation and emission with the MPC horizon.
add_executable(codegen_benchmark codegen_benchmark.cpp)
target_link_libraries(codegen_benchmark
  PRIVATE rmpc::codegen rmpc::test_support fmt::fmt rmpc::compile_options)
