# rmpc::allocator: gperftools' tcmalloc_minimal, linked PRIVATE by the executables that run the
# solver (rmpc, solver_benchmark). Ipopt allocates and frees its iterate vectors at every
# iteration, blocks of a few kB, above glibc's thread cache, so glibc's bins take a visible share
# of a solve; tcmalloc serves them from its thread caches (docs/decisions.md, "tcmalloc";
# solver_benchmark prints which allocator it runs on). Libraries never impose it, and sanitizers bring their own.
option(RMPC_TCMALLOC "Link the solver executables with tcmalloc_minimal" ${PROJECT_IS_TOP_LEVEL})
add_library(rmpc_allocator INTERFACE)
add_library(rmpc::allocator ALIAS rmpc_allocator)
if(RMPC_TCMALLOC AND NOT RMPC_SANITIZERS)
  find_package(PkgConfig REQUIRED)
  pkg_check_modules(TCMALLOC REQUIRED IMPORTED_TARGET libtcmalloc_minimal)
  # Nothing calls tcmalloc by name, so keep the library even where --as-needed is the default.
  target_link_options(rmpc_allocator INTERFACE "LINKER:--no-as-needed")
  target_link_libraries(rmpc_allocator INTERFACE PkgConfig::TCMALLOC)
  target_compile_definitions(rmpc_allocator INTERFACE RMPC_ALLOCATOR="tcmalloc_minimal")
else()
  target_compile_definitions(rmpc_allocator INTERFACE RMPC_ALLOCATOR="glibc malloc")
endif()
