# rmpc::validate: the Euler model against the continuous truth. The actuator models' right-hand
# sides, exact Jacobians and discretisations are generated as C at build time by
# rmpc-actuator-codegen (the expression graph runs in the generator, never in this library) and
# integrated with SUNDIALS CVODES (its CVODE API, plus forward sensitivities; CVODE and CVODES
# define the same symbols, so one program links only CVODES).
find_package(SUNDIALS 6 REQUIRED CONFIG COMPONENTS cvodes nvecserial sunmatrixdense sunlinsoldense)

set(out "${CMAKE_CURRENT_BINARY_DIR}/generated")
add_custom_command(
  OUTPUT "${out}/actuator_models.c" "${out}/actuator_models.h"
  COMMAND rmpc-actuator-codegen --out "${out}"
  DEPENDS rmpc-actuator-codegen
  COMMENT "Generating the actuator models' C"
  VERBATIM)
add_library(rmpc_actuator_models STATIC "${out}/actuator_models.c")
target_include_directories(rmpc_actuator_models PUBLIC "$<BUILD_INTERFACE:${out}>")
target_link_libraries(rmpc_actuator_models PRIVATE m)
set_target_properties(rmpc_actuator_models PROPERTIES C_STANDARD 99 C_STANDARD_REQUIRED ON
                                                      POSITION_INDEPENDENT_CODE ON)

add_library(rmpc_validate
  src/accuracy_sweep.cpp
  src/actuator_functions.cpp
  src/cvode_integrator.cpp
  src/jacobian_check.cpp
  src/run_validation.cpp
  src/xr_constraints.cpp)
add_library(rmpc::validate ALIAS rmpc_validate)
target_include_directories(rmpc_validate
  PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include> $<INSTALL_INTERFACE:include>
  PRIVATE src)
target_compile_features(rmpc_validate PUBLIC cxx_std_20)
target_link_libraries(rmpc_validate
  PUBLIC rmpc::model rmpc::sim rmpc::config rmpc::control rmpc::solver
  PRIVATE rmpc_actuator_models SUNDIALS::cvodes SUNDIALS::nvecserial
          SUNDIALS::sunmatrixdense SUNDIALS::sunlinsoldense fmt::fmt rmpc::compile_options)
