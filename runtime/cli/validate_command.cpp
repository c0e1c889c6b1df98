// rmpc validate: the Euler model against the continuous truth (rmpc::validate). A run (from its
// CSV, or run here) is replayed through CVODE with an actuator model; --sweep varies the sample
// time and the actuator model on the scenario's nominal task.
#include <fmt/format.h>

#include <cstdint>
#include <cstdio>
#include <filesystem>
#include <optional>
#include <stdexcept>
#include <string>
#include <string_view>
#include <vector>

#include "cli_command.h"
#include "output_check.h"
#include "rmpc/io/output_files.h"
#include "rmpc/sim/run_csv.h"
#include "rmpc/sim/run_matches.h"
#include "rmpc/sim/scenario.h"
#include "rmpc/validate/accuracy_sweep.h"
#include "rmpc/validate/run_validation.h"
#include "run_scenario.h"
#include "scenario_source.h"

namespace rmpc::cli {
namespace {

model::ActuatorModel actuator_named(const std::string& name) {
  for (model::ActuatorModel m : model::kActuatorModels)
    if (model::actuator_name(m) == name) return m;
  throw UsageError(fmt::format("--actuator '{}' must be zoh, lag or second-order", name));
}

// Which actuator model reads each parameter flag: given for a run validated with another model
// it would silently change nothing.
struct ParameterFlag {
  std::string_view flag;
  model::ActuatorModel used_by;
};
constexpr ParameterFlag kParameterFlags[] = {{"--tau", model::ActuatorModel::kFirstOrderLag},
                                             {"--omega", model::ActuatorModel::kSecondOrder},
                                             {"--zeta", model::ActuatorModel::kSecondOrder},
                                             {"--accel-max", model::ActuatorModel::kSecondOrder}};

void check_parameters_used(const std::vector<std::string_view>& given,
                           const std::optional<model::ActuatorModel>& actuator, bool sweep) {
  if (sweep && !actuator) return;  // every model runs
  const model::ActuatorModel m = actuator.value_or(model::ActuatorModel::kZeroOrderHold);
  for (const ParameterFlag& p : kParameterFlags)
    for (std::string_view g : given)
      if (g == p.flag && p.used_by != m)
        throw UsageError(fmt::format("{} is a parameter of --actuator {}, not of {}", p.flag,
                                     model::actuator_name(p.used_by), model::actuator_name(m)));
}

// The dense points a run's validation keeps, bounded before CVODE starts.
void check_dense_points(const sim::RunResult& run, int per_sample) {
  const auto total = static_cast<std::int64_t>(run.samples.size()) * per_sample;
  if (total > config::limits::kMaxDensePointsPerRun)
    throw std::runtime_error(fmt::format(
        "{} samples x {} dense points per sample = {} dense points, over the limit of {}: give "
        "fewer --dense-points",
        run.samples.size(), per_sample, total, config::limits::kMaxDensePointsPerRun));
}

// What `rmpc validate` was asked to do, its arguments read and checked.
struct ValidateRequest {
  ScenarioSource source{ScenarioSource::SeedWithScenario::kRefused};
  std::filesystem::path run_file, dense_csv;
  std::string controller;
  bool sweep = false;
  validate::ValidationOptions o;
  validate::SweepOptions so;  // its own tolerances and density unless given
  std::optional<model::ActuatorModel> actuator;
};

// The flags, each checked as it is read; then the combination.
void read_request(const Arguments& args, ValidateRequest& q) {
  std::optional<double> rtol, atol;
  std::optional<int> dense_points;
  std::vector<std::string_view> parameters_given;
  namespace limits = config::limits;
  validate::ValidationOptions& o = q.o;
  FlagReader r("validate", args);
  while (r.next()) {
    const std::string_view f = r.flag();
    if (q.source.read(r)) continue;
    if (f == "--run")
      q.run_file = r.value();
    else if (f == "--controller")
      q.controller = r.value();
    else if (f == "--sweep")
      q.sweep = true;
    else if (f == "--dense-csv")
      q.dense_csv = r.value();
    else if (f == "--actuator")
      q.actuator = o.actuator = actuator_named(r.value());
    else if (f == "--tau")
      o.parameters.tau = r.number_in(limits::kActuatorTimeConstant);
    else if (f == "--omega")
      o.parameters.omega = r.number_in(limits::kNaturalFrequency);
    else if (f == "--zeta")
      o.parameters.zeta = r.number_in(limits::kDampingRatio);
    else if (f == "--accel-max")
      o.parameters.accel_max = r.number_in(limits::kAcceleration);
    else if (f == "--method") {
      const std::string m = r.value();
      if (m != "bdf" && m != "adams") throw UsageError("--method must be bdf or adams");
      o.cvode.method = m == "bdf" ? validate::CvodeOptions::Method::kBdf
                                  : validate::CvodeOptions::Method::kAdams;
    } else if (f == "--rtol")
      rtol = r.number_in(limits::kRelativeTolerance);
    else if (f == "--atol")
      atol = r.number_in(limits::kAbsoluteTolerance);
    else if (f == "--dense-points")
      dense_points = static_cast<int>(r.integer_in(1, limits::kMaxDensePoints));
    else
      r.unknown();
    if (f == "--tau" || f == "--omega" || f == "--zeta" || f == "--accel-max")
      parameters_given.push_back(f);
  }
  q.source.check();
  const int sources =
      (q.sweep ? 1 : 0) + (q.run_file.empty() ? 0 : 1) + (q.controller.empty() ? 0 : 1);
  if (sources != 1)
    throw UsageError("give exactly one of --run FILE, --controller rmpc|ssm and --sweep");
  if (!q.controller.empty() && q.controller != "rmpc" && q.controller != "ssm")
    throw UsageError("--controller must be rmpc or ssm");
  if (q.sweep && !q.dense_csv.empty()) throw UsageError("--dense-csv needs --run or --controller");
  check_parameters_used(parameters_given, q.actuator, q.sweep);
  if (!q.dense_csv.empty()) check_output("--dense-csv", q.dense_csv);

  // What was given overrides the defaults of whichever study runs (they differ: see --help).
  for (validate::CvodeOptions* cvode : {&o.cvode, &q.so.cvode}) {
    cvode->method = o.cvode.method;
    if (rtol) cvode->rtol = *rtol;
    if (atol) cvode->atol = *atol;
  }
  if (dense_points) o.dense_points = q.so.dense_points = *dense_points;
}

// --sweep: the accuracy sweep over the sample times.
int sweep(ValidateRequest& q, const sim::Scenario& file_scenario) {
  q.so.parameters = q.o.parameters;
  if (q.actuator) q.so.models = {*q.actuator};
  set_activity(fmt::format("sweeping the sample times of {}", file_scenario.name));
  const auto rows = validate::accuracy_sweep(file_scenario.arm, file_scenario.task, q.so);
  fmt::print("scenario {}, arm {}\n", file_scenario.name, file_scenario.arm.name);
  validate::print_sweep(stdout, rows, q.so);
  return 0;
}

// A run (read, or made with --controller) replayed through CVODE; its dense trajectory written
// with --dense-csv.
int replay(const ValidateRequest& q, const sim::Scenario& file_scenario) {
  set_activity(q.run_file.empty()
                   ? fmt::format("running {} with {}", file_scenario.name, q.controller)
                   : fmt::format("reading the run {}", q.run_file.string()));
  const sim::RunResult run = q.run_file.empty() ? run_scenario(q.controller, file_scenario)
                                                : sim::read_run_csv(q.run_file);
  const sim::Scenario sc = sim::scenario_of_run(file_scenario, run);  // a run's --seed
  check_dense_points(run, q.o.dense_points);
  set_activity(fmt::format("replaying {} samples through CVODE", run.samples.size()));
  const validate::ValidationReport report = validate::validate_run(sc, run, q.o);
  fmt::print("scenario {}, arm {}, controller {}{}\n", sc.name, sc.arm.name, run.controller,
             q.run_file.empty() ? "" : fmt::format(" (run {})", q.run_file.string()));
  validate::print_validation(stdout, report);
  if (!q.dense_csv.empty()) {
    set_activity(fmt::format("writing {}", q.dense_csv.string()));
    io::OutputFiles out;
    out.write_with(q.dense_csv, [&](const std::filesystem::path& tmp) {
      validate::write_dense_csv(tmp, report);
    });
    out.commit();
    fmt::print("dense trajectory written to {}\n", q.dense_csv.string());
  }
  return 0;
}

int validate(const Arguments& args) {
  ValidateRequest q;
  read_request(args, q);
  set_activity(fmt::format("loading {}", q.source.describe()));
  const sim::Scenario file_scenario = q.source.load();
  return q.sweep ? sweep(q, file_scenario) : replay(q, file_scenario);
}

}  // namespace

extern const CliCommand kValidateCommand{
    "validate",
    "  rmpc validate --scenario FILE (--run RUN.csv | --controller rmpc|ssm) [--dense-csv FILE]\n"
    "  rmpc validate --spec FILE --family NAME --seed S (--run RUN.csv | --controller ...) ...\n"
    "      replays a run's commands through CVODE with an actuator model: joint and P4 errors of\n"
    "      the Euler prediction at the samples, the continuous whole-arm clearance and the\n"
    "      inter-sample violation of X_r, the CVODES check of the discrete Jacobian; with\n"
    "      --spec, --family and --seed, of one run of a campaign (its replay by rmpc simulate)\n"
    "  rmpc validate --scenario FILE --sweep\n"
    "      Euler and RK4 against CVODE for dt 0.2, 0.1, 0.05, 0.02 s and each actuator model, on\n"
    "      the scenario's nominal task (every actuator model, or the one given): errors,\n"
    "      observed orders, inter-sample violations\n"
    "    validate options (default; allowed range): --actuator zoh|lag|second-order (zoh),\n"
    "      --tau S (0.1; [0.001, 10]) of the lag, --omega RAD/S (10; [0.1, 1000]),\n"
    "      --zeta Z (0.8; [0.01, 10]) and --accel-max RAD/S2 (8; [0.01, 1e4]) of second-order,\n"
    "      --method bdf|adams (bdf), --rtol (1e-10, sweep 1e-12; [1e-12, 0.1]),\n"
    "      --atol (1e-12, sweep 1e-14; [1e-15, 1]), --dense-points N per sample\n"
    "      (20, sweep 10; [1, 10000], at most 5e6 in a run)\n",
    validate};

}  // namespace rmpc::cli
