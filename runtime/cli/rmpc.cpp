// rmpc: the closed loop from the command line.
//   rmpc simulate --scenario FILE --controller rmpc|ssm [--csv FILE]
//   rmpc compare  --scenario FILE [--csv-dir DIR]
// Exit codes: 0 done, 1 bad scenario or failed run, 2 bad command line.
#include <fmt/format.h>

#include <cstdio>
#include <exception>
#include <filesystem>
#include <memory>
#include <string>
#include <string_view>
#include <vector>

#include "rmpc/builder/package_builder.h"
#include "rmpc/control/nominal_trajectory.h"
#include "rmpc/control/rmpc_controller.h"
#include "rmpc/control/ssm_controller.h"
#include "rmpc/sim/run_csv.h"
#include "rmpc/sim/scenario.h"
#include "rmpc/sim/simulator.h"
#include "rmpc/sim/summary_table.h"
#include "rmpc/solver/nlp_solver.h"

namespace {

constexpr const char* kUsage = R"(usage:
  rmpc simulate --scenario FILE --controller rmpc|ssm [--csv FILE]
      runs one scenario with one controller, prints its summary and writes the time series
  rmpc compare --scenario FILE [--csv-dir DIR]
      runs the RMPC and the speed-and-separation baseline on the scenario, side by side

The RMPC's solver package is generated for the scenario's arm, compiled and cached on first use
(rmpc::builder; $RMPC_CACHE_DIR, else ~/.cache/rmpc).
exit codes: 0 done, 1 bad scenario or failed run, 2 bad command line
)";

struct UsageError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

struct Args {
  std::string command, controller;
  std::filesystem::path scenario, csv, csv_dir;
};

Args parse(int argc, char** argv) {
  if (argc < 2) throw UsageError("a command is required");
  Args a;
  a.command = argv[1];
  if (a.command != "simulate" && a.command != "compare")
    throw UsageError(fmt::format("unknown command '{}'", a.command));
  for (int i = 2; i < argc; ++i) {
    const std::string_view flag = argv[i];
    auto value = [&]() -> std::string {
      if (i + 1 >= argc) throw UsageError(fmt::format("{} needs a value", flag));
      return argv[++i];
    };
    if (flag == "--scenario")
      a.scenario = value();
    else if (flag == "--controller" && a.command == "simulate")
      a.controller = value();
    else if (flag == "--csv" && a.command == "simulate")
      a.csv = value();
    else if (flag == "--csv-dir" && a.command == "compare")
      a.csv_dir = value();
    else
      throw UsageError(fmt::format("unknown argument '{}' for {}", flag, a.command));
  }
  if (a.scenario.empty()) throw UsageError("--scenario is required");
  if (a.command == "simulate" && a.controller != "rmpc" && a.controller != "ssm")
    throw UsageError("--controller must be rmpc or ssm");
  return a;
}

// Keeps the run-time package alive as long as the controller that uses it.
struct ControllerSet {
  std::unique_ptr<rmpc::builder::BuiltPackage> package;
  std::unique_ptr<rmpc::control::Controller> controller;
};

ControllerSet make_controller(const std::string& kind, const rmpc::sim::Scenario& sc) {
  ControllerSet set;
  rmpc::control::NominalTrajectory trajectory(sc.arm, sc.task);
  if (kind == "ssm") {
    set.controller =
        std::make_unique<rmpc::control::SsmController>(sc.arm, std::move(trajectory), sc.ssm);
    return set;
  }
  set.package = std::make_unique<rmpc::builder::BuiltPackage>(rmpc::builder::build_package(sc.arm));
  rmpc::control::RmpcSettings settings;
  settings.link_radius = sc.link_radius;
  set.controller = std::make_unique<rmpc::control::RmpcController>(
      sc.arm, std::move(trajectory), set.package->library.package(), settings);
  return set;
}

rmpc::sim::RunResult run(const std::string& kind, const rmpc::sim::Scenario& sc) {
  ControllerSet set = make_controller(kind, sc);
  return rmpc::sim::Simulator(sc).run(*set.controller);
}

}  // namespace

int main(int argc, char** argv) {
  for (int i = 1; i < argc; ++i)
    if (std::string_view(argv[i]) == "--help" || std::string_view(argv[i]) == "-h") {
      std::fputs(kUsage, stdout);
      return 0;
    }
  Args args;
  try {
    args = parse(argc, argv);
  } catch (const UsageError& e) {
    fmt::print(stderr, "rmpc: {}\n\n{}", e.what(), kUsage);
    return 2;
  }
  try {
    rmpc::solver::retain_freed_heap();
    const rmpc::sim::Scenario sc = rmpc::sim::load_scenario(args.scenario);
    if (args.command == "simulate") {
      const auto r = run(args.controller, sc);
      rmpc::sim::print_summary(stdout, r.summary, r.controller);
      if (!args.csv.empty()) {
        rmpc::sim::write_run_csv(args.csv, r);
        fmt::print("time series written to {}\n", args.csv.string());
      }
      return 0;
    }
    const auto a = run("rmpc", sc);
    const auto b = run("ssm", sc);
    fmt::print("scenario {}\n", sc.name);
    rmpc::sim::print_summary_pair(stdout, a.summary, "rmpc", b.summary, "ssm");
    if (a.summary.task_done && b.summary.task_done)
      fmt::print("completion time rmpc/ssm: {:.3f} (the paper: 41.46 s / 68.75 s = 0.603)\n",
                 a.summary.completion_time / b.summary.completion_time);
    if (!args.csv_dir.empty()) {
      std::filesystem::create_directories(args.csv_dir);
      rmpc::sim::write_run_csv(args.csv_dir / "rmpc.csv", a);
      rmpc::sim::write_run_csv(args.csv_dir / "ssm.csv", b);
      fmt::print("time series written to {}\n", args.csv_dir.string());
    }
    return 0;
  } catch (const std::exception& e) {
    fmt::print(stderr, "rmpc: {}\n", e.what());
    return 1;
  }
}
