# rmpc::control: the controllers of the closed loop and what they share: the Controller
# interface and its Command and Measurement, the pick-and-place task, the inverse kinematics, the
# phase-based nominal trajectory, the robust invariant set Z and the speed-and-separation
# baseline. Every controller's step() allocates nothing outside Ipopt after its first solves
# (controller.h says when).
add_library(rmpc_control
  src/arm_envelope.cpp
  src/arm_footprint.cpp
  src/bearing_bounds.cpp
  src/arm_inverse_kinematics.cpp
  src/command.cpp
  src/measurement_guard.cpp
  src/nominal_trajectory.cpp
  src/object_sector.cpp
  src/object_tracker.cpp
  src/phase.cpp
  src/radial_box.cpp
  src/rmpc_controller.cpp
  src/rmpc_settings.cpp
  src/robust_invariant_set.cpp
  src/ssm_controller.cpp
  src/station_watch.cpp)
add_library(rmpc::control ALIAS rmpc_control)
target_include_directories(rmpc_control
  PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include> $<INSTALL_INTERFACE:include>
  PRIVATE src)
target_compile_features(rmpc_control PUBLIC cxx_std_20)
target_link_libraries(rmpc_control
  PUBLIC rmpc::model rmpc::config rmpc::solver Eigen3::Eigen
  PRIVATE fmt::fmt rmpc::compile_options)
