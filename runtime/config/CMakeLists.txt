# rmpc::config: the arm configuration file (TOML) and its loader. toml++ stays private: the
# public headers speak only of ArmConfig, the model and the standard library.
add_library(rmpc_config
  src/arm_config.cpp
  src/config_error.cpp)
add_library(rmpc::config ALIAS rmpc_config)
target_include_directories(rmpc_config
  PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include> $<INSTALL_INTERFACE:include>
  PRIVATE src)
target_compile_features(rmpc_config PUBLIC cxx_std_20)
target_link_libraries(rmpc_config
  PUBLIC rmpc::model
  PRIVATE tomlplusplus::tomlplusplus fmt::fmt rmpc::compile_options)
