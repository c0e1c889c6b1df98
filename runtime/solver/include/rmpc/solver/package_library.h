// PackageLibrary: a solver package compiled as a shared object and loaded at run time, so that a
// changed arm runs without rebuilding the program. Owns the dlopen handle; the SolverPackage it
// gives points into the library and must not outlive it.
#pragma once

#include <filesystem>
#include <string>

#include "rmpc/solver/solver_package.h"

namespace rmpc::solver {

class PackageLibrary {
 public:
  // Loads the package whose C symbols start with prefix. Throws std::runtime_error naming the
  // file and the dlerror() text, or the first missing symbol.
  PackageLibrary(const std::filesystem::path& shared_object, const std::string& prefix);
  ~PackageLibrary();
  PackageLibrary(PackageLibrary&& other) noexcept;
  PackageLibrary& operator=(PackageLibrary&& other) noexcept;
  PackageLibrary(const PackageLibrary&) = delete;
  PackageLibrary& operator=(const PackageLibrary&) = delete;

  const SolverPackage& package() const { return package_; }
  const std::filesystem::path& path() const { return path_; }
  // The string <prefix>build_id the library defines (a package built by rmpc::builder names
  // itself there), or empty when it defines none.
  const std::string& build_id() const { return build_id_; }

 private:
  std::filesystem::path path_;
  void* handle_ = nullptr;
  SolverPackage package_;
  std::string build_id_;
};

}  // namespace rmpc::solver
