# rmpc::safety: the safety monitor between a controller and the arm. It depends on the arm's
# kinematics and the Measurement a controller sees, and on nothing of the controllers themselves,
# so a fault in their prediction is not repeated in the check.
add_library(rmpc_safety src/safety_monitor.cpp)
add_library(rmpc::safety ALIAS rmpc_safety)
target_include_directories(rmpc_safety
  PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include> $<INSTALL_INTERFACE:include>)
target_compile_features(rmpc_safety PUBLIC cxx_std_20)
target_link_libraries(rmpc_safety
  PUBLIC rmpc::model rmpc::control Eigen3::Eigen
  PRIVATE rmpc::compile_options)
