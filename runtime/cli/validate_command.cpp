// rmpc validate: the Euler model against the continuous truth (rmpc::validate). A run (from its
// CSV, or run here) is replayed through CVODE with an actuator model; --sweep varies the sample
// time and the actuator model on the scenario's nominal task.
#include <fmt/format.h>

#include <cstdio>
#include <filesystem>
#include <optional>
#include <string>

#include "cli_command.h"
#include "rmpc/sim/run_csv.h"
#include "rmpc/sim/scenario.h"
#include "rmpc/validate/accuracy_sweep.h"
#include "rmpc/validate/run_validation.h"
#include "run_scenario.h"

namespace rmpc::cli {
namespace {

model::ActuatorModel actuator_named(const std::string& name) {
  for (model::ActuatorModel m : model::kActuatorModels)
    if (model::actuator_name(m) == name) return m;
  throw UsageError(fmt::format("--actuator '{}' must be zoh, lag or second-order", name));
}

double positive(FlagReader& r) {
  const std::string flag(r.flag());
  const double v = r.number();
  if (!(v > 0.0)) throw UsageError(fmt::format("{} must be positive, got {}", flag, v));
  return v;
}

int validate(const Arguments& args) {
  std::filesystem::path scenario_file, run_file, dense_csv;
  std::string controller;
  bool sweep = false;
  validate::ValidationOptions o;
  validate::SweepOptions so;  // its own tolerances and density unless given
  std::optional<double> rtol, atol;
  std::optional<int> dense_points;
  bool actuator_given = false;
  FlagReader r("validate", args);
  while (r.next()) {
    const std::string_view f = r.flag();
    if (f == "--scenario")
      scenario_file = r.value();
    else if (f == "--run")
      run_file = r.value();
    else if (f == "--controller")
      controller = r.value();
    else if (f == "--sweep")
      sweep = true;
    else if (f == "--dense-csv")
      dense_csv = r.value();
    else if (f == "--actuator") {
      o.actuator = actuator_named(r.value());
      actuator_given = true;
    } else if (f == "--tau")
      o.parameters.tau = positive(r);
    else if (f == "--omega")
      o.parameters.omega = positive(r);
    else if (f == "--zeta")
      o.parameters.zeta = positive(r);
    else if (f == "--accel-max")
      o.parameters.accel_max = positive(r);
    else if (f == "--method") {
      const std::string m = r.value();
      if (m != "bdf" && m != "adams") throw UsageError("--method must be bdf or adams");
      o.cvode.method = m == "bdf" ? validate::CvodeOptions::Method::kBdf
                                  : validate::CvodeOptions::Method::kAdams;
    } else if (f == "--rtol")
      rtol = positive(r);
    else if (f == "--atol")
      atol = positive(r);
    else if (f == "--dense-points") {
      const long n = r.integer();
      if (n < 1 || n > 10000) throw UsageError("--dense-points must be in 1..10000");
      dense_points = static_cast<int>(n);
    } else
      r.unknown();
  }
  if (scenario_file.empty()) throw UsageError("--scenario is required");
  const int sources = (sweep ? 1 : 0) + (run_file.empty() ? 0 : 1) + (controller.empty() ? 0 : 1);
  if (sources != 1)
    throw UsageError("give exactly one of --run FILE, --controller rmpc|ssm and --sweep");
  if (!controller.empty() && controller != "rmpc" && controller != "ssm")
    throw UsageError("--controller must be rmpc or ssm");
  if (sweep && !dense_csv.empty()) throw UsageError("--dense-csv needs --run or --controller");

  // What was given overrides the defaults of whichever study runs (they differ: see --help).
  for (validate::CvodeOptions* cvode : {&o.cvode, &so.cvode}) {
    cvode->method = o.cvode.method;
    if (rtol) cvode->rtol = *rtol;
    if (atol) cvode->atol = *atol;
  }
  if (dense_points) o.dense_points = so.dense_points = *dense_points;

  const sim::Scenario file_scenario = sim::load_scenario(scenario_file);
  if (sweep) {
    so.parameters = o.parameters;
    if (actuator_given) so.models = {o.actuator};
    const auto rows = validate::accuracy_sweep(file_scenario.arm, file_scenario.task, so);
    fmt::print("scenario {}, arm {}\n", file_scenario.name, file_scenario.arm.name);
    validate::print_sweep(stdout, rows, so);
    return 0;
  }
  const sim::RunResult run =
      run_file.empty() ? run_scenario(controller, file_scenario) : sim::read_run_csv(run_file);
  const sim::Scenario sc = sim::scenario_of_run(file_scenario, run);  // a run's --seed
  const validate::ValidationReport report = validate::validate_run(sc, run, o);
  fmt::print("scenario {}, arm {}, controller {}{}\n", sc.name, sc.arm.name, run.controller,
             run_file.empty() ? "" : fmt::format(" (run {})", run_file.string()));
  validate::print_validation(stdout, report);
  if (!dense_csv.empty()) {
    validate::write_dense_csv(dense_csv, report);
    fmt::print("dense trajectory written to {}\n", dense_csv.string());
  }
  return 0;
}

}  // namespace

extern const CliCommand kValidateCommand{
    "validate",
    "  rmpc validate --scenario FILE (--run RUN.csv | --controller rmpc|ssm) [--dense-csv FILE]\n"
    "      replays a run's commands through CVODE with an actuator model: joint and P4 errors of\n"
    "      the Euler prediction at the samples, the continuous whole-arm clearance and the\n"
    "      inter-sample violation of X_r, the CVODES check of the discrete Jacobian\n"
    "  rmpc validate --scenario FILE --sweep\n"
    "      Euler and RK4 against CVODE for dt 0.2, 0.1, 0.05, 0.02 s and each actuator model, on\n"
    "      the scenario's nominal task (every actuator model, or the one given): errors,\n"
    "      observed orders, inter-sample violations\n"
    "    validate options: --actuator zoh|lag|second-order (zoh), --tau S (0.1),\n"
    "      --omega RAD/S (10), --zeta Z (0.8), --accel-max RAD/S2 (8), --method bdf|adams (bdf),\n"
    "      --rtol (1e-10; sweep 1e-12), --atol (1e-12; sweep 1e-14), --dense-points N per\n"
    "      sample (20; sweep 10)\n",
    validate};

}  // namespace rmpc::cli
