# rmpc::sim: the closed-loop simulator: scenario files, the sensor model, whole-arm clearance,
# the loop over a control::Controller, and its CSV and summary output. toml++ and fmt stay private.
add_library(rmpc_sim
  src/arm_clearance.cpp
  src/batch_comparison.cpp
  src/controller_settings.cpp
  src/csv_columns.cpp
  src/csv_line_reader.cpp
  src/fault_reader.cpp
  src/fault_injector.cpp
  src/motion_paths.cpp
  src/motion_reader.cpp
  src/object_generator.cpp
  src/plan_csv.cpp
  src/run_csv.cpp
  src/run_event.cpp
  src/run_events_csv.cpp
  src/plant.cpp
  src/run_matches.cpp
  src/run_summary.cpp
  src/scenario.cpp
  src/sensor_model.cpp
  src/sorted_statistics.cpp
  src/simulator.cpp
  src/summary_statistics.cpp
  src/summary_table.cpp
  src/time_lost.cpp)
add_library(rmpc::sim ALIAS rmpc_sim)
target_include_directories(rmpc_sim
  PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include> $<INSTALL_INTERFACE:include>
  PRIVATE src internal)
target_compile_features(rmpc_sim PUBLIC cxx_std_20)
target_link_libraries(rmpc_sim
  PUBLIC rmpc::config rmpc::model rmpc::control rmpc::safety
  PRIVATE rmpc::config_toml_reader tomlplusplus::tomlplusplus fmt::fmt rmpc::compile_options)

# rmpc::sim_fault_reader: the [faults] table's reader (internal/rmpc/sim/fault_reader.h), for the
# campaign specs' fault families. Link it PRIVATE: it brings toml++.
add_library(rmpc_sim_fault_reader INTERFACE)
add_library(rmpc::sim_fault_reader ALIAS rmpc_sim_fault_reader)
target_include_directories(rmpc_sim_fault_reader
  INTERFACE $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/internal>)
target_link_libraries(rmpc_sim_fault_reader INTERFACE rmpc::sim rmpc::config_toml_reader)
