# The firmware example: a bare-metal program for QEMU's mps2-an386 (Cortex-M4F) that evaluates
# generated C on fixed inputs and prints the results through semihosting (main.c, startup.S,
# mps2-an386.ld). Its C is generated at build time, in double and in float, into
# <build>/examples/firmware/<real>/ (and loop-<real>/ with the horizon-loop form, --loop):
#   firmware_kinematics.{c,h}  the arm's points, the tightened constraints and Algorithm 1's
#                              safety check (firmware-package, this directory)
#   default_arm_n20.{c,h}      the paper-rmpc NLP package of the default arm, N = 20 (rmpc-codegen)
# tests/firmware_qemu_test cross-compiles and runs it, and compares it with the host build.
add_executable(firmware-package firmware_package.cpp)
target_link_libraries(firmware-package PRIVATE rmpc::codegen rmpc::config fmt::fmt
                                               rmpc::compile_options)

set(config "${PROJECT_SOURCE_DIR}/examples/arms/default-arm.toml")
set(outputs)
foreach(form double float loop-double loop-float)
  string(REPLACE "loop-" "" real ${form})
  set(loop)
  if(form MATCHES "^loop-")
    set(loop --loop)
  endif()
  set(out "${CMAKE_CURRENT_BINARY_DIR}/${form}")
  add_custom_command(
    OUTPUT "${out}/firmware_kinematics.c" "${out}/firmware_kinematics.h"
           "${out}/default_arm_n20.c" "${out}/default_arm_n20.h"
    COMMAND firmware-package --config "${config}" --out "${out}" --real ${real}
    COMMAND rmpc-codegen --config "${config}" --horizon 20 --name default_arm_n20 --real ${real}
            ${loop} --out "${out}"
    DEPENDS "${config}" firmware-package rmpc-codegen
    COMMENT "Generating the firmware example's C (${form})"
    VERBATIM)
  list(APPEND outputs "${out}/firmware_kinematics.c" "${out}/default_arm_n20.c")
endforeach()
add_custom_target(firmware-sources ALL DEPENDS ${outputs})
set(RMPC_FIRMWARE_SOURCE_DIR "${CMAKE_CURRENT_SOURCE_DIR}" CACHE INTERNAL "")
set(RMPC_FIRMWARE_BINARY_DIR "${CMAKE_CURRENT_BINARY_DIR}" CACHE INTERNAL "")
