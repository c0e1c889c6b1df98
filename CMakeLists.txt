cmake_minimum_required(VERSION 3.25)
project(rmpc VERSION 0.1.0 DESCRIPTION "Robust MPC toolchain for robot arms" LANGUAGES C CXX)

option(RMPC_WERROR "Treat compiler warnings as errors" OFF)
set(RMPC_SANITIZERS "" CACHE STRING "Sanitizers for every project target, e.g. address,undefined")
option(RMPC_BUILD_TESTS "Build the tests" ON)

find_program(RMPC_CCACHE ccache)
if(RMPC_CCACHE)
  set(CMAKE_C_COMPILER_LAUNCHER "${RMPC_CCACHE}")
  set(CMAKE_CXX_COMPILER_LAUNCHER "${RMPC_CCACHE}")
endif()

list(APPEND CMAKE_MODULE_PATH "${CMAKE_CURRENT_SOURCE_DIR}/cmake")
include(RmpcCompileOptions)
include(RmpcAllocator)
include(RmpcSolverPackage)

find_package(Eigen3 3.4 REQUIRED CONFIG)
find_package(fmt 9 REQUIRED CONFIG)
find_package(tomlplusplus 3 REQUIRED CONFIG)

add_subdirectory(codegen)
add_subdirectory(runtime)
add_subdirectory(generated)
add_subdirectory(examples/firmware)
add_subdirectory(tests/support)
add_subdirectory(bench)

if(RMPC_BUILD_TESTS)
  find_package(Catch2 2 REQUIRED CONFIG)
  enable_testing()
  add_subdirectory(tests)
endif()
