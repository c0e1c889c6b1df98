# rmpc::nlp: symbolic NLPs (the reference problem paper-rmpc, the closed loop's whole-arm-rmpc)
# and their C solver packages.
add_library(rmpc_nlp src/nlp.cpp src/paper_rmpc.cpp src/package_source.cpp src/whole_arm_rmpc.cpp
                     src/formulation.cpp)
add_library(rmpc::nlp ALIAS rmpc_nlp)
target_include_directories(rmpc_nlp PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
                                           $<INSTALL_INTERFACE:include>)
target_link_libraries(rmpc_nlp PUBLIC rmpc::codegen PRIVATE rmpc::compile_options)
