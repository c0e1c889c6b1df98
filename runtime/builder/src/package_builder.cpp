#include "rmpc/builder/package_builder.h"

#include <fcntl.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <fmt/format.h>
#include <cerrno>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <sstream>
#include <stdexcept>
#include <vector>

#include "rmpc/nlp/solver_package.h"

extern char** environ;

namespace rmpc::builder {
namespace {

std::uint64_t fnv1a(std::string_view a, std::string_view b) {
  std::uint64_t h = 0xcbf29ce484222325ULL;
  for (std::string_view s : {a, b})
    for (unsigned char c : s) {
      h ^= c;
      h *= 0x100000001b3ULL;
    }
  return h;
}

std::filesystem::path default_cache() {
  if (const char* d = std::getenv("RMPC_CACHE_DIR"); d && *d) return d;
  if (const char* d = std::getenv("XDG_CACHE_HOME"); d && *d)
    return std::filesystem::path(d) / "rmpc";
  if (const char* d = std::getenv("HOME"); d && *d)
    return std::filesystem::path(d) / ".cache" / "rmpc";
  return std::filesystem::temp_directory_path() / "rmpc-cache";
}

void write_file(const std::filesystem::path& p, const std::string& text) {
  std::ofstream os(p, std::ios::binary);
  os << text;
  os.close();
  if (!os) throw std::runtime_error("cannot write '" + p.string() + "'");
}

// Runs argv with stdout and stderr into log; returns the exit status, or -1 if it could not start.
int run(const std::vector<std::string>& argv, const std::filesystem::path& log, int& spawn_errno) {
  posix_spawn_file_actions_t actions;
  posix_spawn_file_actions_init(&actions);
  posix_spawn_file_actions_addopen(&actions, 1, log.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
  posix_spawn_file_actions_adddup2(&actions, 1, 2);
  std::vector<char*> args;
  for (const auto& a : argv) args.push_back(const_cast<char*>(a.c_str()));
  args.push_back(nullptr);
  pid_t pid = 0;
  spawn_errno = posix_spawnp(&pid, args[0], &actions, nullptr, args.data(), environ);
  posix_spawn_file_actions_destroy(&actions);
  if (spawn_errno != 0) return -1;
  int status = 0;
  while (waitpid(pid, &status, 0) < 0 && errno == EINTR) {
  }
  return WIFEXITED(status) ? WEXITSTATUS(status)
                           : 128 + (WIFSIGNALED(status) ? WTERMSIG(status) : 0);
}

std::string read_file(const std::filesystem::path& p) {
  std::ifstream in(p);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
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
      nlp::solver_package(nlp::make_nlp(options.formulation, arm, horizon), name, cg);
  const std::string header = package.header(), source = package.source();
  const std::uint64_t hash = fnv1a(header, source);

  const std::filesystem::path dir =
      (options.cache_dir.empty() ? default_cache() : options.cache_dir) /
      fmt::format("{}-{:016x}", name, hash);
  const std::filesystem::path so = dir / ("lib" + name + ".so");
  if (std::filesystem::exists(so)) return {solver::PackageLibrary(so, cg.prefix), hash, true};

  std::error_code ec;
  std::filesystem::create_directories(dir, ec);
  if (ec)
    throw std::runtime_error("cannot create the package cache '" + dir.string() +
                             "': " + ec.message());
  write_file(dir / (name + ".h"), header);
  write_file(dir / (name + ".c"), source);

  std::string compiler = options.compiler;
  if (compiler.empty()) {
    const char* cc = std::getenv("CC");
    compiler = cc && *cc ? cc : "cc";
  }
  // Built under a temporary name and renamed, so a concurrent or interrupted build never leaves
  // a half-written library where the cache would find it.
  const std::filesystem::path tmp =
      dir / fmt::format("lib{}.so.tmp{}", name, static_cast<long>(getpid()));
  const std::filesystem::path log = dir / "build.log";
  int err = 0;
  const int status = run({compiler, "-std=c99", "-O2", "-fPIC", "-shared", "-o", tmp.string(),
                          (dir / (name + ".c")).string(), "-lm"},
                         log, err);
  if (status < 0)
    throw std::runtime_error(
        fmt::format("cannot run the C compiler '{}': {} (set CC or install one)", compiler,
                    std::strerror(err)));
  if (status != 0)
    throw std::runtime_error(fmt::format("the C compiler '{}' failed (exit {}) on '{}':\n{}",
                                         compiler, status, (dir / (name + ".c")).string(),
                                         read_file(log)));
  std::filesystem::rename(tmp, so, ec);
  if (ec) throw std::runtime_error("cannot install '" + so.string() + "': " + ec.message());
  return {solver::PackageLibrary(so, cg.prefix), hash, false};
}

}  // namespace rmpc::builder
