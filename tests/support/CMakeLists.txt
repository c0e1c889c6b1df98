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
