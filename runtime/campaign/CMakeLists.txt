# rmpc::campaign: Monte-Carlo campaigns: a spec of scenario families (TOML), its runs on a pool
# of worker threads, their records in SQLite (resumable), and the statistics per family and
# controller, on threads or across the ranks of an MPI job. SQLite (Debian's libsqlite3-dev),
# MPI (libopenmpi-dev, optional: RMPC_WITH_MPI), toml++ and fmt stay private.
find_package(SQLite3 REQUIRED)
find_package(Threads REQUIRED)
option(RMPC_WITH_MPI "Run campaigns across MPI ranks when an MPI library is found" ON)
if(RMPC_WITH_MPI)
  find_package(MPI COMPONENTS C)
endif()
add_library(rmpc_campaign
  src/campaign_pool.cpp
  src/campaign_runner.cpp
  src/campaign_spec.cpp
  src/campaign_statistics.cpp
  src/clopper_pearson.cpp
  src/closed_loop_run.cpp
  src/mpi_launch.cpp
  src/result_store.cpp
  src/run_queue.cpp
  src/stored_campaign_spec.cpp
  src/run_record.cpp)
add_library(rmpc::campaign ALIAS rmpc_campaign)
target_include_directories(rmpc_campaign
  PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include> $<INSTALL_INTERFACE:include>)
target_compile_features(rmpc_campaign PUBLIC cxx_std_20)
target_link_libraries(rmpc_campaign
  PUBLIC rmpc::sim rmpc::control rmpc::solver rmpc::config rmpc::builder
  PRIVATE rmpc::config_toml_reader rmpc::sim_fault_reader SQLite::SQLite3 Threads::Threads
          tomlplusplus::tomlplusplus fmt::fmt rmpc::compile_options)
if(MPI_C_FOUND)
  target_sources(rmpc_campaign PRIVATE src/mpi_campaign.cpp)
  target_link_libraries(rmpc_campaign PRIVATE MPI::MPI_C)
  # The C API from C++: not the deprecated C++ bindings that mpi.h would pull in.
  set_source_files_properties(src/mpi_campaign.cpp PROPERTIES
                              COMPILE_DEFINITIONS "OMPI_SKIP_MPICXX=1;MPICH_SKIP_MPICXX=1")
  message(STATUS "rmpc campaign: MPI ${MPI_C_VERSION} (${MPIEXEC_EXECUTABLE})")
else()
  target_sources(rmpc_campaign PRIVATE src/mpi_campaign_unavailable.cpp)
  message(STATUS "rmpc campaign: no MPI, campaigns run on threads only")
endif()
