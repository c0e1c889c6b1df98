# rmpc::builder: generate, compile and load a solver package at run time (the one runtime target
# that links the code generator).
add_library(rmpc_builder src/package_builder.cpp src/cache_entry.cpp)
add_library(rmpc::builder ALIAS rmpc_builder)
target_include_directories(rmpc_builder
  PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include> $<INSTALL_INTERFACE:include>)
# rmpc::nlp is public for nlp::Formulation in the options.
target_link_libraries(rmpc_builder PUBLIC rmpc::solver rmpc::config rmpc::nlp
                                   PRIVATE fmt::fmt rmpc::compile_options)
