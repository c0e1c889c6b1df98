# FindIpopt: Debian's coinor-libipopt-dev through its pkg-config file, as the imported target
# Ipopt::Ipopt (include path, the HAVE_CSTDDEF its headers need, libipopt and its MUMPS).
find_package(PkgConfig QUIET REQUIRED)
pkg_check_modules(PC_IPOPT QUIET IMPORTED_TARGET ipopt)
include(FindPackageHandleStandardArgs)
find_package_handle_standard_args(Ipopt REQUIRED_VARS PC_IPOPT_FOUND VERSION_VAR PC_IPOPT_VERSION)
if(Ipopt_FOUND AND NOT TARGET Ipopt::Ipopt)
  add_library(Ipopt::Ipopt INTERFACE IMPORTED)
  target_link_libraries(Ipopt::Ipopt INTERFACE PkgConfig::PC_IPOPT)
endif()
