include(RmpcAddTest)

add_library(rmpc_catch_main STATIC catch_main.cpp)
target_link_libraries(rmpc_catch_main PUBLIC Catch2::Catch2 PRIVATE rmpc::compile_options)

# Fixtures shared by the tests and the benchmarks.
add_library(rmpc_test_support INTERFACE)
add_library(rmpc::test_support ALIAS rmpc_test_support)
target_include_directories(rmpc_test_support INTERFACE support)
target_link_libraries(rmpc_test_support INTERFACE rmpc::codegen)

rmpc_add_test(expr_test LIBS rmpc::codegen)
rmpc_add_test(arm_config_test LIBS rmpc::config)
target_compile_definitions(arm_config_test PRIVATE RMPC_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
