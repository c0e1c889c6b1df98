# rmpc::solver: Ipopt over generated solver packages. Links packages, never the expression graph.
find_package(Ipopt REQUIRED)
find_package(AMD REQUIRED)

add_library(rmpc_solver src/ipopt_blas.cpp src/ipopt_clock.cpp src/layout_block.cpp src/ldl_kernel.cpp src/ma27_ldl.cpp
  src/nlp_solver.cpp src/package_library.cpp src/package_tnlp.cpp
  src/solver_package.cpp src/sparse_ldl.cpp)
add_library(rmpc::solver ALIAS rmpc_solver)
target_include_directories(rmpc_solver
  PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include> $<INSTALL_INTERFACE:include>
  PRIVATE src)
target_compile_features(rmpc_solver PUBLIC cxx_std_20)
target_link_libraries(rmpc_solver PRIVATE Ipopt::Ipopt AMD::AMD AMD::CAMD ${CMAKE_DL_LIBS} rmpc::compile_options)
# Nothing calls ipopt_clock.cpp's Ipopt::CpuTime or ipopt_blas.cpp's Ipopt::IpBlasIdamax by name:
# they replace libipopt's own. This makes the linker take both files from the static library into
# every program that uses rmpc::solver.
target_link_options(rmpc_solver INTERFACE "LINKER:--undefined=_ZN5Ipopt7CpuTimeEv"
  "LINKER:--undefined=_ZN5Ipopt12IpBlasIdamaxEiPKdi")
