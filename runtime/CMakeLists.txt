add_subdirectory(config)
add_subdirectory(solver)
add_subdirectory(builder)
add_subdirectory(control)
