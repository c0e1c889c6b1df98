include(RmpcAddTest)

add_library(rmpc_catch_main STATIC catch_main.cpp)
target_link_libraries(rmpc_catch_main PUBLIC Catch2::Catch2 PRIVATE rmpc::compile_options)

rmpc_add_test(expr_test LIBS rmpc::codegen)
