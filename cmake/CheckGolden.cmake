# Generates the 2-stage horizon-loop package of the default arm and fails if it differs by a byte
# from tests/golden/loop_arm_n2.c and .h: the loop driver, its tables and the stage functions as
# the code generator emits them. After a change to the emitter that is meant, regenerate them
# from the source directory with
#   <build>/runtime/codegen_tool/rmpc-codegen --config examples/arms/default-arm.toml \
#     --horizon 2 --loop --name loop_arm_n2 --out tests/golden
# and review the diff before committing it.
# Usage: cmake -DGENERATOR=<rmpc-codegen> -DSOURCE_DIR=<repo> -DWORK_DIR=<scratch> -P CheckGolden.cmake
file(REMOVE_RECURSE "${WORK_DIR}")
execute_process(
  COMMAND "${GENERATOR}" --config examples/arms/default-arm.toml --horizon 2 --loop
          --name loop_arm_n2 --out "${WORK_DIR}"
  WORKING_DIRECTORY "${SOURCE_DIR}"
  RESULT_VARIABLE status)
if(NOT status EQUAL 0)
  message(FATAL_ERROR "rmpc-codegen --loop --horizon 2 failed with status ${status}")
endif()
foreach(f loop_arm_n2.c loop_arm_n2.h)
  execute_process(COMMAND ${CMAKE_COMMAND} -E compare_files "${WORK_DIR}/${f}"
                                                            "${SOURCE_DIR}/tests/golden/${f}"
                  RESULT_VARIABLE differs)
  if(differs)
    message(FATAL_ERROR "${WORK_DIR}/${f} differs from tests/golden/${f}: if the change is "
                        "meant, regenerate it as cmake/CheckGolden.cmake says")
  endif()
endforeach()
message(STATUS "the 2-stage loop package matches tests/golden/")
