// PackageBuilder: the run-time regeneration path, and the only part of the runtime that calls
// into the code generator. For an arm it generates the solver package, compiles it with the
// system C compiler into a shared object and loads it, so a changed geometry runs without
// rebuilding the program. Shared objects are cached by the hash of the generated code (a
// function of the arm file and the horizon): the same arm loads at once the second time.
//
// The cache is verified before anything in it is loaded: a shared object is opened only when it
// is a regular file whose size and content hash are those its manifest recorded after a
// successful build, and it is used only when the build id it defines is the expected one (the
// package's name and code hash). Anything else (a truncated, corrupted, replaced or missing
// file, one copied from another package) is rebuilt and replaced, and the reason returned.
// Processes building the same package take turns under a lock in its cache directory.
#pragma once

#include <cstdint>
#include <filesystem>
#include <functional>
#include <string>

#include "rmpc/config/arm_config.h"
#include "rmpc/nlp/formulation.h"
#include "rmpc/solver/package_library.h"

namespace rmpc::builder {

struct PackageBuildOptions {
  // Where shared objects are kept. Empty: $RMPC_CACHE_DIR, else $XDG_CACHE_HOME/rmpc, else
  // $HOME/.cache/rmpc, else the system's temporary directory.
  std::filesystem::path cache_dir;
  // The C compiler. Empty: $CC, else cc.
  std::string compiler;
  int horizon = 0;  // 0: the arm's controller.horizon
  nlp::Formulation formulation = nlp::Formulation::kPaperRmpc;
  // Called before a compilation (which takes seconds), with the package's name, the cache
  // directory it is built in, and whether a cached build was there but unusable; e.g. to tell
  // the user why the first run waits. Not called when the cached package loads.
  using OnBuild =
      std::function<void(const std::string& name, const std::filesystem::path& dir, bool rebuild)>;
  OnBuild on_build;
};

struct BuiltPackage {
  solver::PackageLibrary library;
  std::uint64_t hash = 0;
  bool from_cache = false;  // true when no compilation was needed
  // Why the cached package was not used, naming the file (empty when it was, or there was none).
  std::string rebuilt_because;
};

// Throws std::runtime_error naming the compiler when it cannot be run, with the compiler's
// output (also kept in the cache as build.log) when the compilation fails, and naming the path
// and the cause when the cache cannot be written.
BuiltPackage build_package(const config::ArmConfig& arm, const PackageBuildOptions& options = {});

}  // namespace rmpc::builder
