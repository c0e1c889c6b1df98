# A project of its own that builds on rmpc: it generates the solver package of its arm
# (arms/my-arm.toml) at build time and solves the arm's reference problem, cold and then warm.
# With an installed rmpc (cmake --install, or the .deb):
#   cmake -S examples/consumer -B build/consumer -DCMAKE_PREFIX_PATH=<rmpc's prefix>
# With rmpc's source tree instead (add_subdirectory; only the libraries and rmpc-codegen build):
#   cmake -S examples/consumer -B build/consumer -DRMPC_SOURCE_DIR=<rmpc's checkout>
cmake_minimum_required(VERSION 3.25)
project(rmpc_consumer LANGUAGES CXX)  # no C: rmpc_add_solver_package enables it

set(RMPC_SOURCE_DIR "" CACHE PATH "rmpc's source tree, to build it here instead of finding it")
if(RMPC_SOURCE_DIR)
  add_subdirectory(${RMPC_SOURCE_DIR} rmpc EXCLUDE_FROM_ALL)
else()
  find_package(rmpc 0.1 REQUIRED COMPONENTS solver codegen config)  # config: the arm file
endif()

rmpc_add_solver_package(my_arm_pkg CONFIG arms/my-arm.toml NAME my_arm)

add_executable(consumer main.cpp)
target_compile_features(consumer PRIVATE cxx_std_20)
target_link_libraries(consumer PRIVATE my_arm_pkg rmpc::solver rmpc::config)
# The arm file the package was made from, read again for the parameters.
target_compile_definitions(consumer PRIVATE
                           MY_ARM_FILE="${CMAKE_CURRENT_SOURCE_DIR}/arms/my-arm.toml")
