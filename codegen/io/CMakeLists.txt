# rmpc::io: the files a command writes, all or nothing (OutputFiles). Below both the generator and
# the runtime, so that rmpc-codegen and rmpc write their outputs the same way.
add_library(rmpc_io src/output_files.cpp)
add_library(rmpc::io ALIAS rmpc_io)
target_include_directories(rmpc_io PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
                                          $<INSTALL_INTERFACE:include>)
target_compile_features(rmpc_io PUBLIC cxx_std_20)
target_link_libraries(rmpc_io PRIVATE fmt::fmt rmpc::compile_options)
