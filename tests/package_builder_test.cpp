// The run-time path: a package generated, compiled with the system C compiler and loaded gives
// the same solves as the linked one; the second load comes from the cache; a damaged, replaced or
// foreign cache entry is rebuilt before anything loads it; two processes building the same
// package take turns; a missing or failing compiler, or a cache that cannot be written, is a
// clear error naming the path.
#include <fcntl.h>
#include <sys/wait.h>
#include <unistd.h>

#include <catch2/catch.hpp>

#include <cstring>
#include <filesystem>
#include <fstream>
#include <functional>
#include <random>
#include <sstream>
#include <stdexcept>

#include "default_arm_n20.h"
#include "reference_instances.h"
#include "rmpc/builder/package_builder.h"
#include "rmpc/config/arm_config.h"
#include "rmpc/solver/nlp_solver.h"

namespace {

namespace fs = std::filesystem;
using Catch::Contains;

struct TempDir {
  fs::path path;
  TempDir() {
    std::random_device rd;
    path = fs::temp_directory_path() / ("rmpc-builder-test-" + std::to_string(rd()));
    fs::create_directories(path);
  }
  ~TempDir() {
    std::error_code ec;
    fs::remove_all(path, ec);
  }
};

rmpc::config::ArmConfig default_arm() {
  return rmpc::config::load_arm_config(RMPC_SOURCE_DIR "/examples/arms/default-arm.toml");
}

std::string read_text(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

void write_text(const fs::path& p, const std::string& text) {
  std::ofstream(p, std::ios::binary | std::ios::trunc) << text;
}

fs::path manifest_of(const fs::path& so) {
  return fs::path(so.string() + ".manifest");
}

// g at the initial guess of reference instance 3: one call into w0 and one into g of the package.
std::vector<double> g_at_w0(const rmpc::solver::SolverPackage& pkg) {
  const auto p = rmpc_test::reference_instance(3, {pkg.horizon(), 0.2, 0.1, 4.97});
  std::vector<double> work(static_cast<std::size_t>(pkg.max_work_size()) + 1);
  std::vector<double> w(static_cast<std::size_t>(pkg.w0().nnz()));
  std::vector<double> g(static_cast<std::size_t>(pkg.g().nnz()));
  const double* a0[] = {p.data()};
  double* r0[] = {w.data()};
  const double* a1[] = {w.data(), p.data()};
  double* r1[] = {g.data()};
  if (pkg.w0().eval(a0, r0, work.data()) != 0 || pkg.g().eval(a1, r1, work.data()) != 0)
    throw std::runtime_error("the package's w0 or g failed");
  return g;
}

void solves_as_linked(const rmpc::solver::SolverPackage& package) {
  rmpc::solver::NlpSolver loaded(package);
  rmpc::solver::NlpSolver linked(RMPC_SOLVER_PACKAGE(default_arm_n20_));
  CHECK(loaded.package().jac_g().nnz() == linked.package().jac_g().nnz());
  CHECK(loaded.package().hess_l().nnz() == linked.package().hess_l().nnz());
  CHECK(g_at_w0(loaded.package()) == g_at_w0(linked.package()));
  for (int i = 0; i < 5; ++i) {
    const auto p = rmpc_test::reference_instance(i * 17);
    const auto a = loaded.solve(p), b = linked.solve(p);
    CHECK(a.status == b.status);
    CHECK(a.iterations == b.iterations);
    CHECK(a.objective == Approx(b.objective).epsilon(1e-12));
  }
}

void flip_byte(const fs::path& p, std::uintmax_t at) {
  std::fstream f(p, std::ios::binary | std::ios::in | std::ios::out);
  f.seekg(static_cast<std::streamoff>(at));
  const char c = static_cast<char>(f.get() ^ 0x5a);
  f.seekp(static_cast<std::streamoff>(at));
  f.put(c);
}

}  // namespace

TEST_CASE("a package compiled at run time solves exactly as the linked one") {
  TempDir cache;
  rmpc::builder::PackageBuildOptions o;
  o.cache_dir = cache.path;
  fs::path so;
  std::uint64_t hash = 0;
  {
    const auto built = rmpc::builder::build_package(default_arm(), o);
    CHECK_FALSE(built.from_cache);
    CHECK(built.rebuilt_because.empty());
    solves_as_linked(built.library.package());
    so = built.library.path();
    hash = built.hash;
  }
  {
    // The same arm again: loaded from the cache, no compiler run.
    const auto again = rmpc::builder::build_package(default_arm(), o);
    CHECK(again.from_cache);
    CHECK(again.hash == hash);
  }
  {
    // One flipped byte in the cached library: rebuilt before anything loads it.
    flip_byte(so, fs::file_size(so) / 2);
    const auto repaired = rmpc::builder::build_package(default_arm(), o);
    CHECK_FALSE(repaired.from_cache);
    CHECK_THAT(repaired.rebuilt_because, Contains(so.string()) && Contains("hashes to"));
    solves_as_linked(repaired.library.package());
  }
  // A changed geometry is a different package.
  auto longer = default_arm();
  longer.links.l3 = 1.2;
  o.horizon = 10;
  const auto other = rmpc::builder::build_package(longer, o);
  CHECK_FALSE(other.from_cache);
  CHECK(other.hash != hash);
  CHECK(other.library.package().horizon() == 10);
  CHECK(rmpc::solver::NlpSolver(other.library.package())
            .solve(rmpc_test::reference_instance(3, {10, 0.2, 0.1, 4.97}))
            .success);
  // The closed loop's problem is another package, with its own name and layout.
  o.horizon = 0;
  o.formulation = rmpc::nlp::Formulation::kWholeArmRmpc;
  const auto whole = rmpc::builder::build_package(default_arm(), o);
  CHECK(whole.hash != hash);
  CHECK(whole.library.package().name() == "default_arm_whole_n20_");
  CHECK(whole.library.package().n_p() == 5 * 20 + 5);
  CHECK(whole.library.package().stage_g() == 21);  // whole_arm_rmpc.h: 21 per stage
}

TEST_CASE("a damaged or foreign cache entry is rebuilt and never loaded") {
  TempDir cache;
  rmpc::builder::PackageBuildOptions o;
  o.cache_dir = cache.path;
  o.horizon = 3;  // a small package, quick to compile again and again
  std::vector<double> good;
  fs::path so;
  {
    const auto b = rmpc::builder::build_package(default_arm(), o);
    good = g_at_w0(b.library.package());
    so = b.library.path();
  }
  const fs::path manifest = manifest_of(so);
  const std::string good_manifest = read_text(manifest);
  // The same arm with a longer forearm: the same package name and symbols, other numbers.
  auto longer = default_arm();
  longer.links.l3 = 1.2;
  fs::path other_so;
  {
    const auto b = rmpc::builder::build_package(longer, o);
    CHECK(g_at_w0(b.library.package()) != good);
    other_so = b.library.path();
  }
  CHECK(other_so.filename() == so.filename());
  // The other package's manifest, made to name this package: its size and hash match the copy.
  std::string forged = read_text(manifest_of(other_so));
  const auto line = [](const std::string& text) {
    const auto at = text.find("\npackage ") + 1;
    return text.substr(at, text.find('\n', at) - at);
  };
  forged.replace(forged.find(line(forged)), line(forged).size(), line(good_manifest));
  REQUIRE(forged != read_text(manifest_of(other_so)));

  struct Damage {
    const char* what;
    std::function<void()> apply;
    const char* reason;
  };
  const Damage damages[] = {
      {"truncated", [&] { fs::resize_file(so, fs::file_size(so) / 2); }, "bytes, its manifest"},
      {"a byte flipped", [&] { flip_byte(so, fs::file_size(so) / 3); }, "hashes to"},
      {"empty", [&] { fs::resize_file(so, 0); }, "is 0 bytes"},
      {"garbage of the same size", [&] { write_text(so, std::string(fs::file_size(so), '\x7f')); },
       "hashes to"},
      {"a directory in its place",
       [&] {
         fs::remove(so);
         fs::create_directories(so / "inside");
       },
       "is a directory"},
      {"no manifest", [&] { fs::remove(manifest); }, "has no manifest"},
      {"its manifest cut short", [&] { fs::resize_file(manifest, fs::file_size(manifest) - 3); },
       "is not one"},
      {"its manifest garbage", [&] { write_text(manifest, "\x7f\n\n size -1\n"); }, "is not one"},
      {"its manifest huge", [&] { write_text(manifest, std::string(1 << 20, '\n')); },
       "at most 4096 bytes"},
      {"another arm's, with its manifest",
       [&] {
         fs::copy_file(other_so, so, fs::copy_options::overwrite_existing);
         fs::copy_file(manifest_of(other_so), manifest, fs::copy_options::overwrite_existing);
       },
       "is for package"},
      {"another arm's, with a manifest that names this package",
       [&] {
         fs::copy_file(other_so, so, fs::copy_options::overwrite_existing);
         write_text(manifest, forged);
       },
       "identifies itself as"},
  };
  for (const Damage& d : damages) {
    INFO("the cached library: " << d.what);
    d.apply();
    const auto b = rmpc::builder::build_package(default_arm(), o);
    CHECK_FALSE(b.from_cache);
    CHECK_THAT(b.rebuilt_because, Contains(so.string()) && Contains(d.reason));
    CHECK(g_at_w0(b.library.package()) == good);
    CHECK(read_text(manifest) == good_manifest);
  }
  {
    const auto b = rmpc::builder::build_package(default_arm(), o);
    CHECK(b.from_cache);
    CHECK(b.rebuilt_because.empty());
  }
  // A build needs the log's place: a directory there is named, not taken for a missing compiler.
  fs::remove(so);
  const fs::path log = so.parent_path() / "build.log";
  fs::remove(log);
  fs::create_directories(log / "inside");
  CHECK_THROWS_WITH(rmpc::builder::build_package(default_arm(), o),
                    Contains(log.string()) && Contains("is a directory"));
  fs::remove_all(log);
  // What a killed build left is never trusted, and the next build removes it.
  const fs::path leftover = so.string() + ".tmp.99999";
  write_text(leftover, "half a library");
  const auto b = rmpc::builder::build_package(default_arm(), o);
  CHECK_THAT(b.rebuilt_because, Contains(so.string()) && Contains("missing"));
  CHECK(g_at_w0(b.library.package()) == good);
  CHECK(fs::is_regular_file(log));
  CHECK_FALSE(fs::exists(leftover));
}

TEST_CASE("two processes building the same package take turns and agree") {
  TempDir cache;
  rmpc::builder::PackageBuildOptions o;
  o.cache_dir = cache.path;
  o.horizon = 3;
  int start[2];
  REQUIRE(pipe(start) == 0);
  struct Child {
    pid_t pid = -1;
    int out = -1;
  };
  Child children[2];
  for (Child& c : children) {
    int out[2];
    REQUIRE(pipe(out) == 0);
    c.pid = fork();
    REQUIRE(c.pid >= 0);
    if (c.pid == 0) {
      // Both wait for the parent's go, then build; the exit code says how it went.
      close(start[1]);
      close(out[0]);
      char go;
      (void)!read(start[0], &go, 1);
      int code = 2;
      try {
        const auto b = rmpc::builder::build_package(default_arm(), o);
        const auto g = g_at_w0(b.library.package());
        const auto bytes = static_cast<ssize_t>(g.size() * sizeof(double));
        code = write(out[1], g.data(), static_cast<std::size_t>(bytes)) == bytes
                   ? (b.from_cache ? 10 : 11)
                   : 3;
      } catch (...) {
      }
      _exit(code);
    }
    close(out[1]);
    c.out = out[0];
  }
  close(start[0]);
  close(start[1]);  // go
  int compiled = 0, cached = 0;
  std::vector<std::vector<double>> results;
  for (Child& c : children) {
    std::string bytes;
    char buf[4096];
    for (ssize_t n; (n = read(c.out, buf, sizeof buf)) > 0;)
      bytes.append(buf, static_cast<std::size_t>(n));
    close(c.out);
    int status = 0;
    REQUIRE(waitpid(c.pid, &status, 0) == c.pid);
    REQUIRE(WIFEXITED(status));
    compiled += WEXITSTATUS(status) == 11;
    cached += WEXITSTATUS(status) == 10;
    std::vector<double> g(bytes.size() / sizeof(double));
    std::memcpy(g.data(), bytes.data(), g.size() * sizeof(double));
    results.push_back(g);
  }
  CHECK(compiled == 1);
  CHECK(cached == 1);
  const auto b = rmpc::builder::build_package(default_arm(), o);
  CHECK(b.from_cache);
  CHECK(results[0] == g_at_w0(b.library.package()));
  CHECK(results[1] == results[0]);
}

TEST_CASE("a missing or failing compiler is a clear error") {
  TempDir cache;
  rmpc::builder::PackageBuildOptions o;
  o.cache_dir = cache.path;
  o.horizon = 3;
  o.compiler = "/nonexistent/bin/cc";
  CHECK_THROWS_WITH(rmpc::builder::build_package(default_arm(), o),
                    Contains("cannot run the C compiler '/nonexistent/bin/cc'"));
  o.compiler = "false";  // runs, fails
  CHECK_THROWS_WITH(rmpc::builder::build_package(default_arm(), o),
                    Contains("the C compiler 'false' failed"));
  // A compiler that writes half a library and fails: its words are in the error, and nothing
  // it wrote is left where the cache would look.
  const fs::path fake = cache.path / "fake-cc";
  write_text(fake,
             "#!/bin/sh\n"
             "while [ $# -gt 0 ]; do [ \"$1\" = -o ] && echo half > \"$2\"; shift; done\n"
             "echo 'fake-cc: error: out of memory' >&2\n"
             "exit 1\n");
  fs::permissions(fake, fs::perms::owner_all);
  o.compiler = fake.string();
  CHECK_THROWS_WITH(rmpc::builder::build_package(default_arm(), o),
                    Contains("fake-cc: error: out of memory") && Contains("build.log"));
  for (const auto& e : fs::recursive_directory_iterator(cache.path)) {
    INFO(e.path());
    CHECK(e.path().extension() != ".so");
    CHECK(e.path().extension() != ".manifest");
    CHECK(e.path().string().find(".tmp") == std::string::npos);
  }
  // And the real compiler then builds it.
  o.compiler.clear();
  const auto b = rmpc::builder::build_package(default_arm(), o);
  CHECK_FALSE(b.from_cache);
  CHECK(b.library.package().horizon() == 3);
}

TEST_CASE("a cache that cannot be written names the path and the cause") {
  TempDir dir;
  write_text(dir.path / "file", "not a directory\n");
  rmpc::builder::PackageBuildOptions o;
  o.cache_dir = dir.path / "file" / "cache";
  o.horizon = 3;
  CHECK_THROWS_WITH(
      rmpc::builder::build_package(default_arm(), o),
      Contains((dir.path / "file" / "cache").string()) && Contains("Not a directory"));
}

TEST_CASE("loading a file that is not a package names it") {
  TempDir dir;
  CHECK_THROWS_WITH(rmpc::solver::PackageLibrary(dir.path / "missing.so", "x_"),
                    Contains("missing.so"));
}
