# rmpc::model: the header-only arm model (rmpc/model/), for targets that need the arm's equations
# without the expression graph.
add_library(rmpc_model INTERFACE)
add_library(rmpc::model ALIAS rmpc_model)
target_include_directories(rmpc_model
  INTERFACE $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include> $<INSTALL_INTERFACE:include>)
target_compile_features(rmpc_model INTERFACE cxx_std_20)
target_link_libraries(rmpc_model INTERFACE Eigen3::Eigen)

add_subdirectory(io)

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
  src/stage_loop.cpp
  src/substitute.cpp
  src/topological_order.cpp)
add_library(rmpc::codegen ALIAS rmpc_codegen)
target_include_directories(rmpc_codegen
  PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include> $<INSTALL_INTERFACE:include>
  PRIVATE src)
target_compile_features(rmpc_codegen PUBLIC cxx_std_20)
target_link_libraries(rmpc_codegen
  PUBLIC Eigen3::Eigen rmpc::model
  PRIVATE fmt::fmt rmpc::io rmpc::compile_options)
add_subdirectory(nlp)

# rmpc-actuator-codegen: the C of the continuous actuator models for rmpc::validate.
add_executable(rmpc-actuator-codegen tools/rmpc_actuator_codegen.cpp)
target_link_libraries(rmpc-actuator-codegen PRIVATE rmpc::codegen fmt::fmt rmpc::compile_options)
