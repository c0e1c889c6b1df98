# rmpc::test_support: fixtures shared by the tests and the benchmarks. Defined from the top level
# before bench/ and tests/, so the benchmarks build with RMPC_BUILD_TESTS=OFF too.
add_library(rmpc_test_support INTERFACE)
add_library(rmpc::test_support ALIAS rmpc_test_support)
target_include_directories(rmpc_test_support INTERFACE ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(rmpc_test_support INTERFACE rmpc::codegen)

# rmpc::limit_malloc: LimitMalloc and the program's replacements of operator new it needs. An
# object library, so that the replacements are linked in whether or not a test names a symbol of
# the file; only the tests that count allocations link it.
add_library(rmpc_limit_malloc OBJECT limit_malloc.cpp)
add_library(rmpc::limit_malloc ALIAS rmpc_limit_malloc)
target_include_directories(rmpc_limit_malloc INTERFACE ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(rmpc_limit_malloc PUBLIC ${CMAKE_DL_LIBS} PRIVATE rmpc::compile_options)

# rmpc::solver_test_support: the reference problem's instances and KktCapture, for the tests and
# the benchmarks of the solver. Not part of rmpc::solver, nor installed.
if(RMPC_BUILD_TESTS OR RMPC_BUILD_BENCHMARKS)
  find_package(Ipopt REQUIRED)
  add_library(rmpc_solver_test_support STATIC kkt_capture.cpp reference_instances.cpp)
  add_library(rmpc::solver_test_support ALIAS rmpc_solver_test_support)
  target_include_directories(rmpc_solver_test_support PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
  target_link_libraries(rmpc_solver_test_support PUBLIC rmpc::solver
                        PRIVATE Ipopt::Ipopt rmpc::compile_options)
endif()
