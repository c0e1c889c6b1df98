// rmpc-codegen: generates the C solver package of an arm's RMPC problem.
//   rmpc-codegen --config FILE [--horizon N] --out DIR [--prefix NAME] [--real double|float]
//                [--loop] [--formulation paper-rmpc|whole-arm-rmpc] [--integrator euler|rk4]
// Exit codes: 0 written, 1 bad configuration or write failure, 2 bad command line.
#include <fmt/format.h>

#include <charconv>
#include <cstdio>
#include <exception>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <new>
#include <optional>
#include <string>
#include <string_view>

#include "rmpc/config/arm_config.h"
#include "rmpc/config/config_error.h"
#include "rmpc/config/fnv1a.h"
#include "rmpc/config/plausible_range.h"
#include "rmpc/nlp/formulation.h"
#include "rmpc/nlp/package_source.h"
#include "rmpc/version.h"

namespace {

constexpr const char* kUsage = R"(usage: rmpc-codegen --config FILE --out DIR [options]

Generates the C solver package of an RMPC problem for the arm described in FILE:
objective, gradient, constraints, their sparse Jacobian, the lower triangle of the Lagrangian's
Hessian, the initial guess, their sparsity, the dimensions, the bounds and the parameter layout,
as DIR/<NAME>.c and DIR/<NAME>.h.

options:
  --config FILE      arm configuration (TOML), e.g. examples/arms/default-arm.toml
  --out DIR          output directory, created if missing; the .c and the .h are written
                     both or neither, an older pair left as it was on failure
  --horizon N        prediction horizon in [1, 1000] (default: the config's
                     controller.horizon)
  --name NAME        file name and C prefix (default: the arm's name and horizon, e.g.
                     default_arm_n20); the C symbols are NAME_f, NAME_grad_f, ...
  --real TYPE        double (default) or float
  --loop             horizon-loop form: f, grad_f, g, jac_g and hess_l loop over the stages and
                     call functions of one stage, so that the code does not grow with N; same
                     functions, sparsity and results as the default straight-line form
  --formulation F    paper-rmpc (default): the reference problem of the spec, or
                     whole-arm-rmpc: the closed loop's problem, which keeps every link clear
                     (per-stage disks about the base, raised floors for P3 and P4, an
                     interval for the base rotation); the default name gets "_whole"
                     (default_arm_whole_n20)
  --integrator M     the dynamics constraints: euler (default, the paper's eqs. 4-10) or rk4
                     (classical Runge-Kutta of x' = u; exact like Euler under the hold of u)
  --help             this text
  --version          the version and the commit it was built from

example:
  rmpc-codegen --config examples/arms/default-arm.toml --horizon 20 --out mypkg

exit codes: 0 written, 1 bad configuration or output, 2 bad command line
)";

struct Args {
  std::filesystem::path config, out;
  std::optional<int> horizon;
  std::string name;
  rmpc::codegen::CodeGenOptions::Real real = rmpc::codegen::CodeGenOptions::Real::kDouble;
  std::string real_name = "double";
  bool loop = false;
  rmpc::nlp::Formulation formulation = rmpc::nlp::Formulation::kPaperRmpc;
  rmpc::model::Integrator integrator = rmpc::model::Integrator::kEuler;
};

struct UsageError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

// The stages, and so the problem's size and the generator's work, grow with N.
int horizon(const std::string& v) {
  constexpr int kMax = rmpc::config::limits::kMaxHorizon;
  int n = 0;
  const auto [end, ec] = std::from_chars(v.data(), v.data() + v.size(), n);
  if (ec != std::errc() || end != v.data() + v.size())
    throw UsageError(fmt::format("--horizon needs an integer in [1, {}], got '{}'", kMax, v));
  if (n < 1 || n > kMax)
    throw UsageError(fmt::format("--horizon {} is outside the allowed range [1, {}]", n, kMax));
  return n;
}

Args parse(int argc, char** argv) {
  Args a;
  for (int i = 1; i < argc; ++i) {
    const std::string_view flag = argv[i];
    auto value = [&]() -> std::string {
      if (i + 1 >= argc) throw UsageError(fmt::format("{} needs a value", flag));
      return argv[++i];
    };
    if (flag == "--config") {
      a.config = value();
    } else if (flag == "--out") {
      a.out = value();
    } else if (flag == "--horizon") {
      a.horizon = horizon(value());
    } else if (flag == "--name") {
      a.name = value();
    } else if (flag == "--real") {
      a.real_name = value();
      if (a.real_name == "double")
        a.real = rmpc::codegen::CodeGenOptions::Real::kDouble;
      else if (a.real_name == "float")
        a.real = rmpc::codegen::CodeGenOptions::Real::kFloat;
      else
        throw UsageError(fmt::format("--real '{}' must be double or float", a.real_name));
    } else if (flag == "--loop") {
      a.loop = true;
    } else if (flag == "--formulation") {
      try {
        a.formulation = rmpc::nlp::parse_formulation(value());
      } catch (const std::invalid_argument& e) {
        throw UsageError(fmt::format("--formulation: {}", e.what()));
      }
    } else if (flag == "--integrator") {
      const std::string v = value();
      if (v == "euler")
        a.integrator = rmpc::model::Integrator::kEuler;
      else if (v == "rk4")
        a.integrator = rmpc::model::Integrator::kRk4;
      else
        throw UsageError(fmt::format("--integrator '{}' must be euler or rk4", v));
    } else {
      throw UsageError(fmt::format("unknown argument '{}'", flag));
    }
  }
  if (a.config.empty()) throw UsageError("--config is required");
  if (a.out.empty()) throw UsageError("--out is required");
  return a;
}

// FNV-1a over the configuration's bytes: names the exact input of a package, layout and
// comments included, where config::arm_fingerprint names the arm's values (docs/decisions.md,
// "Two digests of an arm").
std::uint64_t file_hash(const std::filesystem::path& p) {
  std::ifstream in(p, std::ios::binary);
  const std::string bytes{std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
  return rmpc::config::fnv1a(bytes);
}

}  // namespace

int main(int argc, char** argv) {
  for (int i = 1; i < argc; ++i)
    if (std::string_view(argv[i]) == "--help" || std::string_view(argv[i]) == "-h") {
      std::fputs(kUsage, stdout);
      return 0;
    }
  if (argc == 2 && std::string_view(argv[1]) == "--version") {
    std::fputs("rmpc-codegen " RMPC_VERSION " (commit " RMPC_GIT_COMMIT ")\n", stdout);
    return 0;
  }
  std::string doing = "reading the command line";  // for the out-of-memory message
  try {
    const Args args = parse(argc, argv);
    doing = fmt::format("loading {}", args.config.string());
    const rmpc::config::ArmConfig arm = rmpc::config::load_arm_config(args.config);
    const int n = args.horizon.value_or(arm.horizon);
    const std::string name =
        args.name.empty() ? rmpc::nlp::package_name(args.formulation, arm.name, n) : args.name;
    const std::string_view problem = rmpc::nlp::formulation_name(args.formulation);
    rmpc::codegen::CodeGenOptions cg;
    cg.prefix = name + "_";
    cg.real = args.real;
    const bool paper = args.formulation == rmpc::nlp::Formulation::kPaperRmpc;
    const bool rk4 = args.integrator == rmpc::model::Integrator::kRk4;
    // The defaults are left out of the note, so generated/ does not change.
    cg.note = {
        fmt::format(
            "Made by: rmpc-codegen --config {} --horizon {} --name {} --real {}{}{}{}",
            args.config.filename().string(), n, name, args.real_name, args.loop ? " --loop" : "",
            paper ? "" : fmt::format(" --formulation {}", problem), rk4 ? " --integrator rk4" : ""),
        fmt::format("Problem {} for arm '{}' (config FNV-1a {:016x}).", problem, arm.name,
                    file_hash(args.config))};
    doing = fmt::format("generating the {}-stage problem {}", n, name);
    rmpc::model::RmpcOptions options = arm.rmpc_options(n);
    options.integrator = args.integrator;
    const rmpc::nlp::Nlp nlp = rmpc::nlp::make_nlp(args.formulation, options);
    const auto package = args.loop ? rmpc::nlp::solver_package_loop(nlp, name, cg)
                                   : rmpc::nlp::solver_package(nlp, name, cg);
    doing = fmt::format("writing {}", args.out.string());
    package.write(args.out);
    fmt::print("rmpc-codegen: wrote {0}.c and {0}.h to {1}\n", name, args.out.string());
    return 0;
  } catch (const UsageError& e) {
    fmt::print(stderr, "rmpc-codegen: {}\n\n{}", e.what(), kUsage);
    return 2;
  } catch (const std::bad_alloc&) {
    std::fprintf(stderr, "rmpc-codegen: out of memory while %s\n", doing.c_str());
    return 1;
  } catch (const std::exception& e) {
    fmt::print(stderr, "rmpc-codegen: {}\n", e.what());
    return 1;
  } catch (...) {
    fmt::print(stderr, "rmpc-codegen: failed with an unknown error while {}\n", doing);
    return 1;
  }
}
