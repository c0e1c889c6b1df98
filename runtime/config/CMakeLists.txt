# rmpc::config: the arm configuration file (TOML) and its loader. toml++ stays private: the
# public headers speak only of ArmConfig, the model and the standard library.
add_library(rmpc_config
  src/arm_config.cpp
  src/arm_fingerprint.cpp
  src/config_error.cpp
  src/plausible_range.cpp)
add_library(rmpc::config ALIAS rmpc_config)
target_include_directories(rmpc_config
  PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include> $<INSTALL_INTERFACE:include>
  PRIVATE src internal)
target_compile_features(rmpc_config PUBLIC cxx_std_20)
target_link_libraries(rmpc_config
  PUBLIC rmpc::model
  PRIVATE tomlplusplus::tomlplusplus fmt::fmt rmpc::compile_options)

# rmpc::config_toml_reader: the loaders' shared TOML checks (internal/rmpc/config/toml_reader.h),
# for other loaders in this project (the simulator's scenarios). Link it PRIVATE: it brings toml++.
add_library(rmpc_config_toml_reader INTERFACE)
add_library(rmpc::config_toml_reader ALIAS rmpc_config_toml_reader)
target_include_directories(rmpc_config_toml_reader
  INTERFACE $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/internal>)
target_link_libraries(rmpc_config_toml_reader
  INTERFACE rmpc::config tomlplusplus::tomlplusplus fmt::fmt)
