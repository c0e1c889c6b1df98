# rmpc_add_solver_package(<target> CONFIG <arm.toml> [HORIZON <N>] [NAME <name>] [REAL double|float]
#                         [LOOP] [FORMULATION paper-rmpc|whole-arm-rmpc])
#
# Generates the C solver package of an arm at build time with rmpc-codegen and compiles it into
# the static library <target>. Its header is <name>.h (NAME defaults to <target>) and its C symbols
# start with <name>_, so RMPC_SOLVER_PACKAGE(<name>_) gives the runtime's function table. The
# package is regenerated whenever the configuration or the generator changes. LOOP gives the
# horizon-loop form (rmpc-codegen --loop); FORMULATION the problem (default paper-rmpc).
#
# The same from the build tree (add_subdirectory of rmpc, which defines the function) and from an
# installation (find_package(rmpc), which includes this file). The package is C: a project that
# did not enable C gets it enabled here, which is why this is a macro (enable_language() must be
# called at directory scope); call it at a CMakeLists.txt's top level, not inside a function.
macro(rmpc_add_solver_package)
  if(NOT CMAKE_C_COMPILER_LOADED)
    enable_language(C)
  endif()
  _rmpc_add_solver_package(${ARGV})
endmacro()

function(_rmpc_add_solver_package target)
  cmake_parse_arguments(ARG "LOOP" "CONFIG;HORIZON;NAME;REAL;FORMULATION" "" ${ARGN})
  if(NOT ARG_CONFIG)
    message(FATAL_ERROR "rmpc_add_solver_package(${target}): CONFIG <arm.toml> is required")
  endif()
  if(NOT ARG_NAME)
    set(ARG_NAME ${target})
  endif()
  get_filename_component(config "${ARG_CONFIG}" ABSOLUTE)
  set(flags --config "${config}" --name ${ARG_NAME})
  if(ARG_HORIZON)
    list(APPEND flags --horizon ${ARG_HORIZON})
  endif()
  if(ARG_REAL)
    list(APPEND flags --real ${ARG_REAL})
  endif()
  if(ARG_FORMULATION)
    list(APPEND flags --formulation ${ARG_FORMULATION})
  endif()
  if(ARG_LOOP)
    list(APPEND flags --loop)
  endif()
  if(TARGET rmpc-codegen)
    set(generator rmpc-codegen)
  elseif(TARGET rmpc::rmpc-codegen)
    set(generator rmpc::rmpc-codegen)  # from an installed rmpc's package configuration
  else()
    message(FATAL_ERROR "rmpc_add_solver_package(${target}): no rmpc-codegen: add rmpc with "
                        "find_package(rmpc) or add_subdirectory first")
  endif()
  set(out "${CMAKE_CURRENT_BINARY_DIR}/${target}")
  add_custom_command(
    OUTPUT "${out}/${ARG_NAME}.c" "${out}/${ARG_NAME}.h"
    COMMAND ${generator} ${flags} --out "${out}"
    DEPENDS "${config}" "$<TARGET_FILE:${generator}>"
    COMMENT "Generating solver package ${ARG_NAME} from ${ARG_CONFIG}"
    VERBATIM)
  add_library(${target} STATIC "${out}/${ARG_NAME}.c")
  target_include_directories(${target} PUBLIC "$<BUILD_INTERFACE:${out}>")
  target_link_libraries(${target} PRIVATE m)
  set_target_properties(${target} PROPERTIES C_STANDARD 99 C_STANDARD_REQUIRED ON)
endfunction()
