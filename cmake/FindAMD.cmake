# FindAMD: SuiteSparse's fill-reducing orderings AMD and CAMD (Debian's libsuitesparse-dev), as
# the imported targets AMD::AMD and AMD::CAMD.
find_path(AMD_INCLUDE_DIR amd.h PATH_SUFFIXES suitesparse)
find_library(AMD_LIBRARY amd)
find_library(AMD_CAMD_LIBRARY camd)
include(FindPackageHandleStandardArgs)
find_package_handle_standard_args(AMD REQUIRED_VARS AMD_LIBRARY AMD_CAMD_LIBRARY AMD_INCLUDE_DIR)
if(AMD_FOUND AND NOT TARGET AMD::AMD)
  add_library(AMD::AMD UNKNOWN IMPORTED)
  set_target_properties(AMD::AMD PROPERTIES IMPORTED_LOCATION "${AMD_LIBRARY}"
                                            INTERFACE_INCLUDE_DIRECTORIES "${AMD_INCLUDE_DIR}")
  add_library(AMD::CAMD UNKNOWN IMPORTED)
  set_target_properties(AMD::CAMD PROPERTIES IMPORTED_LOCATION "${AMD_CAMD_LIBRARY}"
                                             INTERFACE_INCLUDE_DIRECTORIES "${AMD_INCLUDE_DIR}")
endif()
mark_as_advanced(AMD_INCLUDE_DIR AMD_LIBRARY AMD_CAMD_LIBRARY)
