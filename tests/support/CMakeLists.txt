# rmpc::test_support: fixtures shared by the tests and the benchmarks. Defined from the top level
# before bench/ and tests/, so the benchmarks build with RMPC_BUILD_TESTS=OFF too.
add_library(rmpc_test_support INTERFACE)
add_library(rmpc::test_support ALIAS rmpc_test_support)
target_include_directories(rmpc_test_support INTERFACE ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(rmpc_test_support INTERFACE rmpc::codegen)
