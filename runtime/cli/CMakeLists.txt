# rmpc: the closed loop's command line, one file per subcommand (see cli_command.h).
add_executable(rmpc rmpc.cpp cli_command.cpp output_check.cpp run_scenario.cpp
                    simulate_command.cpp compare_command.cpp validate_command.cpp
                    report_command.cpp campaign_command.cpp scenario_source.cpp)
target_link_libraries(rmpc PRIVATE rmpc::campaign rmpc::sim rmpc::report rmpc::control
                                   rmpc::builder rmpc::solver rmpc::validate rmpc::io fmt::fmt
                                   rmpc::allocator rmpc::version
                                   rmpc::compile_options)
