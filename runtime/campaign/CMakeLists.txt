# rmpc::campaign: Monte-Carlo campaigns: a spec of scenario families (TOML), its runs on a pool
# of worker threads, their records in SQLite (resumable), and the statistics per family and
# controller. SQLite (Debian's libsqlite3-dev), toml++ and fmt stay private.
find_package(SQLite3 REQUIRED)
find_package(Threads REQUIRED)
add_library(rmpc_campaign
  src/campaign_pool.cpp
  src/campaign_runner.cpp
  src/campaign_spec.cpp
  src/campaign_statistics.cpp
  src/clopper_pearson.cpp
  src/result_store.cpp
  src/stored_campaign_spec.cpp
  src/run_record.cpp)
add_library(rmpc::campaign ALIAS rmpc_campaign)
target_include_directories(rmpc_campaign
  PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include> $<INSTALL_INTERFACE:include>)
target_compile_features(rmpc_campaign PUBLIC cxx_std_20)
target_link_libraries(rmpc_campaign
  PUBLIC rmpc::sim rmpc::control rmpc::config
  PRIVATE rmpc::builder rmpc::config_toml_reader SQLite::SQLite3 Threads::Threads
          tomlplusplus::tomlplusplus fmt::fmt rmpc::compile_options)
