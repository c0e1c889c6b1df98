// The run-time path: a package generated, compiled with the system C compiler and loaded gives
// the same solves as the linked one; the second load comes from the cache; a missing or failing
// compiler is a clear error.
#include <catch2/catch.hpp>

#include <filesystem>
#include <random>

#include "default_arm_n20.h"
#include "rmpc/builder/package_builder.h"
#include "rmpc/config/arm_config.h"
#include "rmpc/solver/nlp_solver.h"
#include "rmpc/solver/reference_instances.h"

namespace {

struct TempDir {
  std::filesystem::path path;
  TempDir() {
    std::random_device rd;
    path = std::filesystem::temp_directory_path() / ("rmpc-builder-test-" + std::to_string(rd()));
    std::filesystem::create_directories(path);
  }
  ~TempDir() {
    std::error_code ec;
    std::filesystem::remove_all(path, ec);
  }
};

rmpc::config::ArmConfig default_arm() {
  return rmpc::config::load_arm_config(RMPC_SOURCE_DIR "/examples/arms/default-arm.toml");
}

}  // namespace

TEST_CASE("a package compiled at run time solves exactly as the linked one") {
  TempDir cache;
  rmpc::builder::PackageBuildOptions o;
  o.cache_dir = cache.path;
  auto built = rmpc::builder::build_package(default_arm(), o);
  CHECK_FALSE(built.from_cache);
  rmpc::solver::NlpSolver loaded(built.library.package());
  rmpc::solver::NlpSolver linked(RMPC_SOLVER_PACKAGE(default_arm_n20_));
  CHECK(loaded.package().jac_g().nnz() == linked.package().jac_g().nnz());
  CHECK(loaded.package().hess_l().nnz() == linked.package().hess_l().nnz());
  for (int i = 0; i < 5; ++i) {
    const auto p = rmpc::solver::reference_instance(i * 17);
    const auto a = loaded.solve(p), b = linked.solve(p);
    CHECK(a.status == b.status);
    CHECK(a.iterations == b.iterations);
    CHECK(a.objective == Approx(b.objective).epsilon(1e-12));
  }
  // The same arm again: loaded from the cache, no compiler run.
  const auto again = rmpc::builder::build_package(default_arm(), o);
  CHECK(again.from_cache);
  CHECK(again.hash == built.hash);
  // A changed geometry is a different package.
  auto longer = default_arm();
  longer.links.l3 = 1.2;
  o.horizon = 10;
  const auto other = rmpc::builder::build_package(longer, o);
  CHECK_FALSE(other.from_cache);
  CHECK(other.hash != built.hash);
  CHECK(other.library.package().horizon() == 10);
  CHECK(rmpc::solver::NlpSolver(other.library.package())
            .solve(rmpc::solver::reference_instance(3, {10, 0.2, 0.1, 4.97}))
            .success);
  // The closed loop's problem is another package, with its own name and layout.
  o.horizon = 0;
  o.formulation = rmpc::nlp::Formulation::kWholeArmRmpc;
  const auto whole = rmpc::builder::build_package(default_arm(), o);
  CHECK(whole.hash != built.hash);
  CHECK(whole.library.package().name() == "default_arm_whole_n20_");
  CHECK(whole.library.package().n_p() == 5 * 20 + 5);
  CHECK(whole.library.package().stage_g() == 18);
}

TEST_CASE("a missing or failing compiler is a clear error") {
  TempDir cache;
  rmpc::builder::PackageBuildOptions o;
  o.cache_dir = cache.path;
  o.compiler = "/nonexistent/bin/cc";
  CHECK_THROWS_WITH(rmpc::builder::build_package(default_arm(), o),
                    Catch::Contains("cannot run the C compiler '/nonexistent/bin/cc'"));
  o.compiler = "false";  // runs, fails
  CHECK_THROWS_WITH(rmpc::builder::build_package(default_arm(), o),
                    Catch::Contains("the C compiler 'false' failed"));
}

TEST_CASE("loading a file that is not a package names it") {
  TempDir dir;
  CHECK_THROWS_WITH(rmpc::solver::PackageLibrary(dir.path / "missing.so", "x_"),
                    Catch::Contains("missing.so"));
}
