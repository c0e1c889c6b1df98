# Regenerates the checked-in packages with the current generator (as tools/regenerate.sh does)
# and fails if any file differs from what generated/ holds.
# Usage: cmake -DGENERATOR=<rmpc-codegen> -DSOURCE_DIR=<repo> -DWORK_DIR=<scratch> -P CheckGenerated.cmake
file(REMOVE_RECURSE "${WORK_DIR}")
foreach(formulation paper-rmpc whole-arm-rmpc)
  execute_process(
    COMMAND "${GENERATOR}" --config "${SOURCE_DIR}/examples/arms/default-arm.toml" --horizon 20
            --formulation ${formulation} --out "${WORK_DIR}/default-arm"
    RESULT_VARIABLE status)
  if(NOT status EQUAL 0)
    message(FATAL_ERROR "rmpc-codegen --formulation ${formulation} failed with status ${status}")
  endif()
endforeach()
foreach(f default_arm_n20.c default_arm_n20.h default_arm_whole_n20.c default_arm_whole_n20.h)
  execute_process(COMMAND ${CMAKE_COMMAND} -E compare_files "${WORK_DIR}/default-arm/${f}"
                                                            "${SOURCE_DIR}/generated/default-arm/${f}"
                  RESULT_VARIABLE differs)
  if(differs)
    message(FATAL_ERROR "generated/default-arm/${f} is stale: run tools/regenerate.sh and commit it")
  endif()
endforeach()
message(STATUS "generated/ matches the generator")
