#include "rmpc/builder/package_builder.h"

#include <fmt/format.h>

#include <cstdlib>
#include <exception>
#include <optional>
#include <stdexcept>
#include <utility>

#include "cache_entry.h"
#include "rmpc/config/fnv1a.h"
#include "rmpc/nlp/package_source.h"

namespace rmpc::builder {
namespace {

std::filesystem::path default_cache() {
  if (const char* d = std::getenv("RMPC_CACHE_DIR"); d && *d) return d;
  if (const char* d = std::getenv("XDG_CACHE_HOME"); d && *d)
    return std::filesystem::path(d) / "rmpc";
  if (const char* d = std::getenv("HOME"); d && *d)
    return std::filesystem::path(d) / ".cache" / "rmpc";
  return std::filesystem::temp_directory_path() / "rmpc-cache";
}

std::string compiler_of(const PackageBuildOptions& options) {
  if (!options.compiler.empty()) return options.compiler;
  const char* cc = std::getenv("CC");
  return cc && *cc ? cc : "cc";
}

// The library at path if it loads and names itself build_id; otherwise nothing, and why.
std::optional<solver::PackageLibrary> load(const std::filesystem::path& path,
                                           const std::string& prefix, const std::string& build_id,
                                           std::string& why) {
  try {
    solver::PackageLibrary library(path, prefix);
    if (library.build_id() == build_id) return library;
    why = fmt::format("'{}' identifies itself as '{}', not '{}'", path.string(), library.build_id(),
                      build_id);
  } catch (const std::exception& e) {
    why = e.what();
  }
  return std::nullopt;
}

}  // namespace

BuiltPackage build_package(const config::ArmConfig& arm, const PackageBuildOptions& options) {
  const int horizon = options.horizon > 0 ? options.horizon : arm.horizon;
  const std::string name = nlp::package_name(options.formulation, arm.name, horizon);
  codegen::CodeGenOptions cg;
  cg.prefix = name + "_";
  cg.note = {fmt::format("Built at run time by rmpc::builder: {} for arm '{}', horizon {}.",
                         nlp::formulation_name(options.formulation), arm.name, horizon)};
  const auto package =
      nlp::solver_package(nlp::make_nlp(options.formulation, arm.rmpc_options(horizon)), name, cg);
  const std::string header = package.header(), source = package.source();
  const std::uint64_t hash = config::Fnv1a().update(header).update(source).value();
  const std::string build_id = fmt::format("{} {:016x}", name, hash);

  const std::filesystem::path dir =
      (options.cache_dir.empty() ? default_cache() : options.cache_dir) /
      fmt::format("{}-{:016x}", name, hash);
  CacheEntry entry(dir, name, build_id);
  std::string why;
  // Only a library that matches its manifest is opened: a damaged file can crash dlopen.
  const bool occupied = entry.occupied();
  if (occupied && (why = entry.problem()).empty())
    if (auto library = load(entry.library(), cg.prefix, build_id, why))
      return {std::move(*library), hash, true, {}};
  if (options.on_build) options.on_build(name, dir, occupied);
  entry.build(header, source, compiler_of(options));
  std::string wrong;
  auto library = load(entry.library(), cg.prefix, build_id, wrong);
  if (!library) throw std::runtime_error("the package just built does not load: " + wrong);
  return {std::move(*library), hash, false, why};
}

}  // namespace rmpc::builder
