# rmpc::codegen: the symbolic front end (expression graph, differentiation, C emitter).
add_library(rmpc_codegen
  src/algorithm.cpp
  src/code_generator.cpp
  src/differentiation.cpp
  src/expr.cpp
  src/function.cpp
  src/node.cpp
  src/op.cpp
  src/partials.cpp
  src/sparsity.cpp
  src/topological_order.cpp)
add_library(rmpc::codegen ALIAS rmpc_codegen)
target_include_directories(rmpc_codegen
  PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include> $<INSTALL_INTERFACE:include>
  PRIVATE src)
target_compile_features(rmpc_codegen PUBLIC cxx_std_20)
target_link_libraries(rmpc_codegen
  PUBLIC Eigen3::Eigen
  PRIVATE fmt::fmt rmpc::compile_options)
