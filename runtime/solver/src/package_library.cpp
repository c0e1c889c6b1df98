#include "rmpc/solver/package_library.h"

#include <dlfcn.h>

#include <cstring>
#include <stdexcept>
#include <utility>

namespace rmpc::solver {
namespace {

void* open(const std::filesystem::path& path) {
  // RTLD_LOCAL: two packages with the same prefix in one process cannot capture each other.
  void* h = dlopen(path.c_str(), RTLD_NOW | RTLD_LOCAL);
  if (!h)
    throw std::runtime_error("cannot load solver package '" + path.string() + "': " + dlerror());
  return h;
}

SolverPackage load(void* handle, const std::filesystem::path& path, const std::string& prefix) {
  auto sym = [&](const std::string& name) {
    void* p = dlsym(handle, (prefix + name).c_str());
    if (!p)
      throw std::runtime_error("solver package '" + path.string() + "' has no symbol '" + prefix +
                               name + "' (wrong prefix?)");
    return p;
  };
  // POSIX guarantees that dlsym's object pointers convert to function pointers.
  auto fn = [&](const std::string& name) {
    PackageSymbols::Function f;
    f.eval = reinterpret_cast<PackageSymbols::Eval>(sym(name));
    f.work_size = reinterpret_cast<PackageSymbols::Size>(sym(name + "_work_size"));
    f.sparsity_in = reinterpret_cast<PackageSymbols::Pattern>(sym(name + "_sparsity_in"));
    f.sparsity_out = reinterpret_cast<PackageSymbols::Pattern>(sym(name + "_sparsity_out"));
    return f;
  };
  PackageSymbols s;
  s.f = fn("f");
  s.grad_f = fn("grad_f");
  s.g = fn("g");
  s.jac_g = fn("jac_g");
  s.hess_l = fn("hess_l");
  s.w0 = fn("w0");
  s.lbw = static_cast<const double*>(sym("lbw"));
  s.ubw = static_cast<const double*>(sym("ubw"));
  s.lbg = static_cast<const double*>(sym("lbg"));
  s.ubg = static_cast<const double*>(sym("ubg"));
  s.dims = static_cast<const int*>(sym("dims"));
  s.w_block_names = static_cast<const char* const*>(sym("w_block_names"));
  s.w_blocks = static_cast<const int*>(sym("w_blocks"));
  s.g_block_names = static_cast<const char* const*>(sym("g_block_names"));
  s.g_blocks = static_cast<const int*>(sym("g_blocks"));
  s.p_block_names = static_cast<const char* const*>(sym("p_block_names"));
  s.p_blocks = static_cast<const int*>(sym("p_blocks"));
  return SolverPackage(prefix, s);
}

// The package's <prefix>build_id string, if it has one. Bounded, as the loaded file vouches for
// nothing until it matches.
std::string read_build_id(void* handle, const std::string& prefix) {
  const void* p = dlsym(handle, (prefix + "build_id").c_str());
  if (!p) return {};
  const char* s = static_cast<const char*>(p);
  return std::string(s, strnlen(s, 256));
}

}  // namespace

PackageLibrary::PackageLibrary(const std::filesystem::path& shared_object,
                               const std::string& prefix)
    : path_(shared_object),
      handle_(open(shared_object)),
      package_([&] {
        try {
          return load(handle_, path_, prefix);
        } catch (...) {
          dlclose(handle_);
          throw;
        }
      }()),
      build_id_(read_build_id(handle_, prefix)) {}

PackageLibrary::~PackageLibrary() {
  if (handle_) dlclose(handle_);
}

PackageLibrary::PackageLibrary(PackageLibrary&& other) noexcept
    : path_(std::move(other.path_)),
      handle_(std::exchange(other.handle_, nullptr)),
      package_(std::move(other.package_)),
      build_id_(std::move(other.build_id_)) {}

PackageLibrary& PackageLibrary::operator=(PackageLibrary&& other) noexcept {
  if (this != &other) {
    if (handle_) dlclose(handle_);
    path_ = std::move(other.path_);
    handle_ = std::exchange(other.handle_, nullptr);
    package_ = std::move(other.package_);
    build_id_ = std::move(other.build_id_);
  }
  return *this;
}

}  // namespace rmpc::solver
