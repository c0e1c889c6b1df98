cmake_minimum_required(VERSION 3.25)
project(rmpc VERSION 0.1.0 DESCRIPTION "Robust MPC toolchain for robot arms" LANGUAGES C CXX)

option(RMPC_WERROR "Treat compiler warnings as errors" OFF)
set(RMPC_SANITIZERS "" CACHE STRING "Sanitizers for every project target, e.g. address,undefined")
# As a subproject (add_subdirectory) only the libraries and rmpc-codegen are built by default,
# so a consumer needs only their dependencies.
option(RMPC_BUILD_TESTS "Build the tests" ${PROJECT_IS_TOP_LEVEL})
option(RMPC_BUILD_BENCHMARKS "Build the benchmarks (bench/)" ${PROJECT_IS_TOP_LEVEL})
option(RMPC_BUILD_FIRMWARE "Generate the firmware example's C (examples/firmware/)"
       ${PROJECT_IS_TOP_LEVEL})
# rmpc's own libraries bring SUNDIALS (validate), report/node_modules (report) and SQLite (campaign).
option(RMPC_BUILD_CLI "Build rmpc and the libraries only it needs" ${PROJECT_IS_TOP_LEVEL})
option(RMPC_INSTALL "Install rmpc with the project (cmake --install, cpack)" ${PROJECT_IS_TOP_LEVEL})
if(RMPC_BUILD_TESTS AND NOT (RMPC_BUILD_CLI AND RMPC_BUILD_BENCHMARKS AND RMPC_BUILD_FIRMWARE))
  message(FATAL_ERROR "RMPC_BUILD_TESTS needs RMPC_BUILD_CLI, RMPC_BUILD_BENCHMARKS and "
                      "RMPC_BUILD_FIRMWARE (the tests run the tools, the fixtures and the firmware)")
endif()

find_program(RMPC_CCACHE ccache)
if(RMPC_CCACHE)
  set(CMAKE_C_COMPILER_LAUNCHER "${RMPC_CCACHE}")
  set(CMAKE_CXX_COMPILER_LAUNCHER "${RMPC_CCACHE}")
endif()

list(APPEND CMAKE_MODULE_PATH "${CMAKE_CURRENT_SOURCE_DIR}/cmake")
include(GNUInstallDirs)
set(RMPC_INSTALL_REPORTDIR "${CMAKE_INSTALL_DATADIR}/rmpc/report")
include(RmpcVersion)
include(RmpcCompileOptions)
include(RmpcAllocator)
include(RmpcSolverPackage)

find_package(Eigen3 3.4 REQUIRED CONFIG)
find_package(fmt 9 REQUIRED CONFIG)
find_package(tomlplusplus 3 REQUIRED CONFIG)

add_subdirectory(codegen)
add_subdirectory(runtime)
add_subdirectory(generated)
if(RMPC_BUILD_FIRMWARE)
  add_subdirectory(examples/firmware)
endif()
add_subdirectory(tests/support)
if(RMPC_BUILD_BENCHMARKS)
  add_subdirectory(bench)
endif()
if(RMPC_INSTALL)
  include(RmpcInstall)
endif()
if(PROJECT_IS_TOP_LEVEL)
  include(RmpcDebianPackage)
endif()

if(RMPC_BUILD_TESTS)
  find_package(Catch2 2 REQUIRED CONFIG)
  enable_testing()
  add_subdirectory(tests)
endif()
