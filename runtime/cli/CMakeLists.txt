# rmpc: the closed loop's command line (simulate, compare).
add_executable(rmpc rmpc.cpp)
target_link_libraries(rmpc PRIVATE rmpc::sim rmpc::control rmpc::builder rmpc::solver fmt::fmt
                                   rmpc::compile_options)
