# Installs the libraries, both tools, the public headers, the report's assets and the package
# configuration (find_package(rmpc COMPONENTS ...), rmpc.pc). Each component is its own export set,
# so a consumer loads, and finds the dependencies of, only the components it asks for; the
# dependencies between components are spelled out in rmpcConfig.cmake.in.
include(CMakePackageConfigHelpers)

set(RMPC_INSTALL_CMAKEDIR "${CMAKE_INSTALL_LIBDIR}/cmake/rmpc")

# rmpc_install_component(<component> <target>...): the targets, exported as rmpc::<name> without
# the rmpc_ prefix (rmpc_solver is rmpc::solver, as its alias in the build tree).
function(rmpc_install_component component)
  foreach(target ${ARGN})
    string(REGEX REPLACE "^rmpc_" "" name ${target})
    set_target_properties(${target} PROPERTIES EXPORT_NAME ${name})
  endforeach()
  install(TARGETS ${ARGN} EXPORT rmpc_${component}
          ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR} COMPONENT development
          LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR} COMPONENT runtime
          RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR} COMPONENT runtime)
  set(file rmpc_${component}Targets.cmake)
  if(component STREQUAL "Targets")
    set(file rmpcTargets.cmake)
  endif()
  install(EXPORT rmpc_${component} NAMESPACE rmpc:: FILE ${file}
          DESTINATION ${RMPC_INSTALL_CMAKEDIR} COMPONENT development)
endfunction()

# The project's warning and sanitizer target: every library names it (LINK_ONLY) in its link
# interface, so it is exported, and brings a consumer only a sanitized build's link flags.
# rmpcTargets.cmake, always loaded: that target and the tools (rmpc::rmpc-codegen, rmpc::rmpc).
set(tools rmpc_compile_options rmpc-codegen)
if(RMPC_BUILD_CLI)
  list(APPEND tools rmpc)
endif()
rmpc_install_component(Targets ${tools})
# The generator (codegen, with the arm model) needs nothing of the runtime: config fills its
# options.
rmpc_install_component(codegen rmpc_model rmpc_io rmpc_codegen rmpc_nlp)
rmpc_install_component(config rmpc_config rmpc_config_toml_reader)
rmpc_install_component(solver rmpc_solver)
rmpc_install_component(builder rmpc_builder)
rmpc_install_component(control rmpc_control)
rmpc_install_component(sim rmpc_safety rmpc_sim rmpc_sim_fault_reader)
set(RMPC_INSTALLED_COMPONENTS codegen config solver builder control sim)
set(header_dirs codegen/include codegen/io/include codegen/nlp/include runtime/config/include
                runtime/solver/include runtime/builder/include runtime/control/include
                runtime/safety/include runtime/sim/include)
if(RMPC_BUILD_CLI)
  rmpc_install_component(validate rmpc_actuator_models rmpc_validate)
  rmpc_install_component(campaign rmpc_campaign)
  rmpc_install_component(report rmpc_report)  # after campaign, whose targets it links
  list(APPEND RMPC_INSTALLED_COMPONENTS validate campaign report)
  list(APPEND header_dirs runtime/validate/include runtime/report/include
                          runtime/campaign/include)
endif()
foreach(dir ${header_dirs})
  install(DIRECTORY ${PROJECT_SOURCE_DIR}/${dir}/ DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}
          COMPONENT development)
endforeach()

# Whether the campaign library was built with MPI: then its consumers need MPI too.
set(RMPC_CAMPAIGN_MPI OFF)
if(RMPC_BUILD_CLI)
  get_target_property(campaign_libs rmpc_campaign LINK_LIBRARIES)
  if("MPI::MPI_C" IN_LIST campaign_libs)
    set(RMPC_CAMPAIGN_MPI ON)
  endif()
endif()
configure_package_config_file(${PROJECT_SOURCE_DIR}/cmake/rmpcConfig.cmake.in
                              ${PROJECT_BINARY_DIR}/rmpcConfig.cmake
                              INSTALL_DESTINATION ${RMPC_INSTALL_CMAKEDIR})
write_basic_package_version_file(${PROJECT_BINARY_DIR}/rmpcConfigVersion.cmake
                                 COMPATIBILITY SameMinorVersion)
install(FILES ${PROJECT_BINARY_DIR}/rmpcConfig.cmake ${PROJECT_BINARY_DIR}/rmpcConfigVersion.cmake
              ${PROJECT_SOURCE_DIR}/cmake/RmpcSolverPackage.cmake
              ${PROJECT_SOURCE_DIR}/cmake/FindIpopt.cmake ${PROJECT_SOURCE_DIR}/cmake/FindAMD.cmake
        DESTINATION ${RMPC_INSTALL_CMAKEDIR} COMPONENT development)

# rmpc.pc names its prefix relative to itself, so an installation can be moved.
file(RELATIVE_PATH RMPC_PC_TO_PREFIX "/prefix/${CMAKE_INSTALL_LIBDIR}/pkgconfig" "/prefix")
set(RMPC_PC_DL "")
if(CMAKE_DL_LIBS)
  set(RMPC_PC_DL "-l${CMAKE_DL_LIBS}")
endif()
configure_file(${PROJECT_SOURCE_DIR}/cmake/rmpc.pc.in ${PROJECT_BINARY_DIR}/rmpc.pc @ONLY)
install(FILES ${PROJECT_BINARY_DIR}/rmpc.pc DESTINATION ${CMAKE_INSTALL_LIBDIR}/pkgconfig
        COMPONENT development)
