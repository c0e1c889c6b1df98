# `cpack -G DEB` in a build tree: rmpc_<version>_<arch>.deb, for Debian 12, installed under /usr.
# Its dependencies are Debian's packages: the shared libraries the tools link, as dpkg-shlibdeps
# finds them (Ipopt, MUMPS, SuiteSparse, SUNDIALS, fmt, toml++, SQLite, tcmalloc, Open MPI...);
# a C compiler, with which rmpc builds an arm's solver package at run time; and, recommended,
# the development packages find_package(rmpc) needs to link the static libraries.
set(CPACK_PACKAGE_NAME rmpc)
set(CPACK_PACKAGE_VENDOR rmpc)
set(CPACK_PACKAGE_CONTACT "rmpc maintainers <rmpc@localhost>")
set(CPACK_PACKAGE_DESCRIPTION_SUMMARY "${PROJECT_DESCRIPTION}")
set(CPACK_PACKAGING_INSTALL_PREFIX /usr)
set(CPACK_DEBIAN_FILE_NAME DEB-DEFAULT)
set(CPACK_DEBIAN_PACKAGE_SECTION science)
set(CPACK_DEBIAN_PACKAGE_SHLIBDEPS ON)
set(CPACK_DEBIAN_PACKAGE_DEPENDS "gcc | c-compiler, libc6-dev")
set(CPACK_DEBIAN_PACKAGE_RECOMMENDS
    "cmake, pkg-config, g++, libeigen3-dev, libfmt-dev, libtomlplusplus-dev, coinor-libipopt-dev, libsuitesparse-dev, libsundials-dev, libsqlite3-dev")
set(CPACK_STRIP_FILES ON)  # the tools; the static libraries keep their symbols
set(CPACK_GENERATOR DEB)
include(CPack)
