// Mutated command lines of the real rmpc and rmpc-codegen programs, each run as a process in a
// fresh output directory with a time limit. A case is a command line made from the programs'
// flags (valid commands on examples/scenarios/short.toml, then mutated: values replaced by
// awkward numbers, other files or damaged bytes, flags deleted, repeated, swapped or added) or
// pure garbage. It fails when the process is killed by a signal, runs longer than --timeout,
// exits with a code other than 0, 1 or 2, exits 1 or 2 without a message (or with only
// std::bad_alloc), prints a sanitizer report, or fails and leaves a file behind.
//
// An input (and a regression file) is the program ("rmpc" or "rmpc-codegen") and then one
// argument per line; @SCENARIO@, @RANDOM_SCENARIO@, @ARM@, @RUN@, @PLAN@, @SPEC@ (a campaign
// spec on the scenario), @STORE@ (its results, made by rmpc campaign), @EMPTY@, @GARBAGE@,
// @INPUTS@ and @OUT@ (the case's output directory) stand for the files the fuzzer provides.
#include <fcntl.h>
#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <array>
#include <chrono>
#include <csignal>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <memory>
#include <stdexcept>
#include <string>
#include <string_view>
#include <thread>
#include <utility>
#include <vector>

#include "fuzz_driver.h"
#include "mutator.h"
#include "rmpc/config/plausible_range.h"
#include "scratch_directory.h"

namespace {

namespace fs = std::filesystem;
using rmpc::fuzz::FuzzFailure;
using rmpc::fuzz::Mutator;
using rmpc::fuzz::pick;
using rmpc::fuzz::Verdict;
using Args = std::vector<std::string>;

enum class Kind { kScenario, kRun, kArm, kOutFile, kOutDir, kNumber, kWord, kSwitch };

struct Flag {
  std::string_view name;
  Kind kind;
  std::vector<std::string_view> words = {};  // the values a kWord flag takes
};

// Every flag of both programs. --sweep is left out: a valid sweep is minutes under a sanitizer.
const std::vector<Flag>& flags() {
  static const std::vector<Flag> all = {
      {"--scenario", Kind::kScenario},
      {"--spec", Kind::kScenario},
      {"--family", Kind::kWord, {"crossings", "(no objects)", "late"}},
      {"--campaign", Kind::kScenario},
      {"--controller", Kind::kWord, {"rmpc", "ssm"}},
      {"--seed", Kind::kNumber},
      {"--csv", Kind::kOutFile},
      {"--csv-dir", Kind::kOutDir},
      {"--batch", Kind::kNumber},
      {"--run", Kind::kRun},
      {"--dense-csv", Kind::kOutFile},
      {"--dense", Kind::kRun},
      {"--actuator", Kind::kWord, {"zoh", "lag", "second-order"}},
      {"--tau", Kind::kNumber},
      {"--omega", Kind::kNumber},
      {"--zeta", Kind::kNumber},
      {"--accel-max", Kind::kNumber},
      {"--method", Kind::kWord, {"bdf", "adams"}},
      {"--rtol", Kind::kNumber},
      {"--atol", Kind::kNumber},
      {"--dense-points", Kind::kNumber},
      {"--at", Kind::kNumber},
      {"--out", Kind::kOutFile},
      {"--config", Kind::kArm},
      {"--horizon", Kind::kNumber},
      {"--name", Kind::kWord, {"arm_n3", "x", "default_arm_n3"}},
      {"--real", Kind::kWord, {"double", "float"}},
      {"--loop", Kind::kSwitch},
      {"--formulation", Kind::kWord, {"paper-rmpc", "whole-arm-rmpc"}},
      {"--integrator", Kind::kWord, {"euler", "rk4"}},
      {"--help", Kind::kSwitch},
  };
  return all;
}

const Flag* find_flag(std::string_view name) {
  for (const Flag& f : flags())
    if (f.name == name) return &f;
  return nullptr;
}

// Valid commands, each quick on short.toml.
const std::vector<Args>& templates() {
  static const std::vector<Args> all = {
      {"rmpc", "simulate", "--scenario", "@SCENARIO@", "--controller", "ssm"},
      {"rmpc", "simulate", "--scenario", "@SCENARIO@", "--controller", "rmpc", "--csv",
       "@OUT@/run.csv"},
      {"rmpc", "simulate", "--scenario", "@RANDOM_SCENARIO@", "--controller", "ssm", "--seed", "3",
       "--csv", "@OUT@/run.csv"},
      {"rmpc", "compare", "--scenario", "@SCENARIO@", "--csv-dir", "@OUT@/cmp"},
      {"rmpc", "compare", "--scenario", "@RANDOM_SCENARIO@", "--batch", "2", "--seed", "5",
       "--csv-dir", "@OUT@/batch"},
      {"rmpc", "validate", "--scenario", "@SCENARIO@", "--run", "@RUN@", "--actuator", "lag",
       "--tau", "0.1", "--dense-csv", "@OUT@/dense.csv"},
      {"rmpc",           "validate", "--scenario", "@SCENARIO@",
       "--controller",   "ssm",      "--actuator", "second-order",
       "--omega",        "10",       "--zeta",     "0.8",
       "--accel-max",    "8",        "--method",   "adams",
       "--rtol",         "1e-8",     "--atol",     "1e-10",
       "--dense-points", "5"},
      {"rmpc", "report", "--scenario", "@SCENARIO@", "--run", "@RUN@", "--at", "7", "--out",
       "@OUT@/report.html"},
      {"rmpc", "simulate", "--spec", "@SPEC@", "--family", "crossings", "--seed", "1",
       "--controller", "ssm", "--csv", "@OUT@/run.csv"},
      {"rmpc", "report", "--campaign", "@STORE@", "--out", "@OUT@/campaign.html"},
      {"rmpc-codegen", "--config", "@ARM@", "--out", "@OUT@/pkg", "--horizon", "3"},
      {"rmpc-codegen", "--config", "@ARM@", "--out", "@OUT@/pkg", "--horizon", "2", "--loop",
       "--real", "float", "--name", "arm_n2", "--integrator", "rk4"},
      {"rmpc", "--help"},
  };
  return all;
}

constexpr std::array<std::string_view, 10> kCliNumbers = {
    "100000", "1000000", "3", "1", "-5", "0.5", "1e6", "-1e-300", "18446744073709551616", "07"};

std::string value_of(Kind kind, std::mt19937_64& rng) {
  static const std::array<std::string_view, 11> files = {
      "@SCENARIO@", "@RUN@",    "@ARM@",     "@SPEC@",    "@STORE@",       "@EMPTY@",
      "@GARBAGE@",  "@INPUTS@", "/dev/null", "/dev/zero", "/nonexistent/x"};
  static const std::array<std::string_view, 6> outputs = {
      "@OUT@/a.csv", "@OUT@", "@OUT@/missing/dir/a.csv", "/nonexistent/a.csv", "@INPUTS@", ""};
  const auto any = [&](const auto& list) { return std::string(list[pick(rng, list.size())]); };
  switch (kind) {
    case Kind::kScenario:
    case Kind::kRun:
    case Kind::kArm:
      return any(files);
    case Kind::kOutFile:
    case Kind::kOutDir:
      return any(outputs);
    case Kind::kNumber:
      return pick(rng, 2) == 0 ? any(Mutator::interesting_numbers()) : any(kCliNumbers);
    case Kind::kWord:
      if (pick(rng, 2) == 0)
        return any(std::array<std::string_view, 5>{"", "x", "RMPC", "zoh ", "-"});
      break;
    case Kind::kSwitch:
      break;
  }
  const Flag& f = flags()[pick(rng, flags().size())];
  return f.words.empty() ? std::string(f.name) : std::string(f.words[pick(rng, f.words.size())]);
}

// Arguments cannot hold a NUL, and a case is stored one argument a line.
std::string as_argument(std::string s) {
  for (char& c : s)
    if (c == '\0' || c == '\n') c = '_';
  return s;
}

void mutate_command(Args& a, const Mutator& bytes, std::mt19937_64& rng) {
  const std::size_t first = a[0] == "rmpc" ? 2 : 1;  // keep the program (and the subcommand)
  const auto any_arg = [&] { return first + pick(rng, a.size() - first); };
  if (a.size() <= first) {
    a.push_back(std::string(flags()[pick(rng, flags().size())].name));
    return;
  }
  switch (pick(rng, 11)) {
    case 8:
    case 9:
    case 0: {  // a flag's value replaced by another of its kind
      const std::size_t i = any_arg();
      const Flag* f = i > first ? find_flag(a[i - 1]) : nullptr;
      if (f != nullptr && f->kind != Kind::kSwitch) a[i] = value_of(f->kind, rng);
      return;
    }
    case 1: {  // any argument replaced by a value of any kind
      const Kind kinds[] = {Kind::kNumber, Kind::kScenario, Kind::kOutFile, Kind::kWord};
      a[any_arg()] = value_of(kinds[pick(rng, 4)], rng);
      return;
    }
    case 2: {  // an argument's bytes damaged
      std::string& v = a[any_arg()];
      bytes.mutate_once(v, rng);
      v = as_argument(v);
      return;
    }
    case 3:  // an argument removed
      a.erase(a.begin() + static_cast<std::ptrdiff_t>(any_arg()));
      return;
    case 4: {  // an argument repeated
      const std::size_t i = any_arg();
      a.insert(a.begin() + static_cast<std::ptrdiff_t>(i), a[i]);
      return;
    }
    case 5:  // two arguments swapped
      std::swap(a[any_arg()], a[any_arg()]);
      return;
    case 6:
    case 7: {  // a flag added, with a value of its kind
      const Flag& f = flags()[pick(rng, flags().size() - 1)];  // not --help
      const auto at =
          a.begin() + static_cast<std::ptrdiff_t>(first + pick(rng, a.size() - first + 1));
      if (f.kind == Kind::kSwitch) {
        a.insert(at, std::string(f.name));
      } else {
        std::string v = f.kind == Kind::kWord ? std::string(f.words[pick(rng, f.words.size())])
                                              : value_of(f.kind, rng);
        a.insert(a.insert(at, std::string(f.name)) + 1, v);
      }
      return;
    }
    default:  // the subcommand replaced (rmpc's)
      if (a[0] == "rmpc") {
        static const std::array<std::string_view, 7> commands = {
            "simulate", "compare", "validate", "report", "", "simulat", "--version"};
        a[1] = std::string(commands[pick(rng, commands.size())]);
      }
      return;
  }
}

Args garbage(const Mutator& bytes, std::mt19937_64& rng) {
  Args a = {pick(rng, 2) == 0 ? "rmpc" : "rmpc-codegen"};
  for (std::size_t n = pick(rng, 6); n > 0; --n) {
    std::string v = pick(rng, 2) == 0 ? value_of(Kind::kWord, rng) : value_of(Kind::kNumber, rng);
    for (std::size_t m = pick(rng, 3); m > 0; --m) bytes.mutate_once(v, rng);
    a.push_back(as_argument(v));
  }
  return a;
}

// A batch within the limit is real work (two runs per scenario), which a time limit per case
// cannot tell from a hang: the fuzzer makes such batches 2 and leaves those beyond the limit
// (which must be refused up front) as they are.
void keep_batches_small(Args& a) {
  for (std::size_t i = 0; i + 1 < a.size(); ++i) {
    if (a[i] != "--batch") continue;
    char* end = nullptr;
    const double k = std::strtod(a[i + 1].c_str(), &end);
    if (end != a[i + 1].c_str() && *end == '\0' && k > 3 &&
        k <= static_cast<double>(rmpc::config::limits::kMaxBatch))
      a[i + 1] = "2";
  }
}

std::string serialize(const Args& a) {
  std::string s;
  for (const std::string& x : a) s += x + "\n";
  return s;
}

Args deserialize(const std::string& text) {
  Args a;
  for (std::size_t begin = 0; begin < text.size();) {
    const std::size_t nl = text.find('\n', begin);
    const std::size_t end = nl == std::string::npos ? text.size() : nl;
    a.push_back(as_argument(text.substr(begin, end - begin)));
    begin = end + 1;
  }
  return a;
}

std::string replaced(std::string s, std::string_view from, const std::string& to) {
  for (std::size_t at = s.find(from); at != std::string::npos; at = s.find(from, at + to.size()))
    s.replace(at, from.size(), to);
  return s;
}

struct Exit {
  bool timed_out = false;
  int signal = 0;
  int code = 0;
};

// The fuzzer's files, the programs and their limits.
class CommandRunner {
 public:
  explicit CommandRunner(const rmpc::fuzz::FuzzDriver& d)
      : scratch_("cli"),
        rmpc_(d.extra("--rmpc")),
        codegen_(d.extra("--codegen")),
        timeout_s_(std::stod(d.extra("--timeout"))),
        regression_timeout_s_(std::stod(d.extra("--regression-timeout"))),
        environment_(child_environment()) {
    const fs::path inputs = scratch_.path() / "inputs";
    fs::create_directories(inputs);
    const fs::path scenario = fs::absolute(d.extra("--scenario"));
    const fs::path run = fs::absolute(d.extra("--run"));
    // short.toml with two drawn objects, for batches; its arm found from where it now lies.
    std::string random = rmpc::fuzz::read_bytes(scenario);
    random = replaced(random, "count = 0", "count = 2");
    random = replaced(random, "\"../arms/", "\"" + (scenario.parent_path() / "../arms/").string());
    rmpc::fuzz::write_bytes(inputs / "random-short.toml", random);
    make_campaign(scenario, inputs);
    rmpc::fuzz::write_bytes(inputs / "empty.toml", "");
    rmpc::fuzz::write_bytes(inputs / "garbage.toml",
                            "\x7f"
                            "ELF\x01\xff\xfe[[[=\n\0\0\x80");
    places_ = {{"@SCENARIO@", scenario.string()},
               {"@RANDOM_SCENARIO@", (inputs / "random-short.toml").string()},
               {"@ARM@", fs::absolute(d.extra("--arm")).string()},
               {"@RUN@", run.string()},
               {"@PLAN@", fs::path(run).replace_extension(".plan.csv").string()},
               {"@SPEC@", (inputs / "spec.toml").string()},
               {"@STORE@", (inputs / "store.sqlite").string()},
               {"@EMPTY@", (inputs / "empty.toml").string()},
               {"@GARBAGE@", (inputs / "garbage.toml").string()},
               {"@INPUTS@", inputs.string()},
               {"@OUT@", out_dir().string()}};
  }

  fs::path out_dir() const { return scratch_.path() / "out"; }
  double regression_timeout_s() const { return regression_timeout_s_; }
  // A regression file must be refused up front, so it has a shorter limit than a case.
  double timeout_s() const {
    return rmpc::fuzz::replaying_regression() ? regression_timeout_s_ : timeout_s_;
  }

  Args resolve(const Args& a) const {
    Args r;
    for (std::string x : a) {
      for (const auto& [from, to] : places_) x = replaced(x, from, to);
      r.push_back(x);
    }
    return r;
  }

  // Runs `a` (program first) in a fresh output directory; its stderr in `err`.
  Exit run(const Args& a, std::string& err) const {
    fs::remove_all(out_dir());
    fs::create_directories(out_dir());
    const fs::path err_file = scratch_.path() / "stderr", out_file = scratch_.path() / "stdout";
    const std::string program = a.at(0) == "rmpc"        ? rmpc_
                                : a[0] == "rmpc-codegen" ? codegen_
                                                         : a[0];
    std::vector<char*> argv;
    Args args = a;
    args[0] = program;
    for (std::string& x : args) argv.push_back(x.data());
    argv.push_back(nullptr);
    Args env_strings = environment_;
    std::vector<char*> envp;
    for (std::string& x : env_strings) envp.push_back(x.data());
    envp.push_back(nullptr);
    const std::string out_dir_s = out_dir().string();
    const pid_t pid = ::fork();
    if (pid == 0) exec_child(program, argv.data(), envp.data(), out_dir_s, out_file, err_file);
    if (pid < 0) throw std::runtime_error("fork failed");
    Exit e = wait_for(pid);
    err = rmpc::fuzz::read_bytes(err_file).substr(0, 16384);
    return e;
  }

 private:
  // A campaign spec on the scenario (one family, one seed, the baseline: quick) and its results.
  void make_campaign(const fs::path& scenario, const fs::path& inputs) const {
    rmpc::fuzz::write_bytes(
        inputs / "spec.toml",
        "name = \"fuzz\"\nbase = \"" + scenario.string() +
            "\"\nfirst_seed = 1\nseeds = 1\ncontrollers = [\"ssm\"]\n[[families]]\n"
            "name = \"crossings\"\nkind = \"crossing\"\ncount = [1, 2]\nstart = [0.0, 8.0]\n"
            "radius = [0.2, 0.4]\nheight = [2.0, 4.5]\nspeed = [0.3, 1.0]\n"
            "miss_distance = [2.6, 4.5]\nstation_clearance = 0.0\n");
    const std::string command = "'" + rmpc_ + "' campaign --spec '" +
                                (inputs / "spec.toml").string() + "' --out '" +
                                (inputs / "store.sqlite").string() + "' --workers 1 >/dev/null";
    if (std::system(command.c_str()) != 0)
      throw std::runtime_error("the fuzzer's campaign failed: " + command);
  }

  // In the child: its own process group (so a timeout kills what it starts too), the output
  // directory as working directory, output to files, a memory limit, the program.
  [[noreturn]] static void exec_child(const std::string& program, char** argv, char** envp,
                                      const std::string& cwd, const fs::path& out,
                                      const fs::path& err) {
    ::setpgid(0, 0);
    const int o = ::open(out.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
    const int e = ::open(err.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
    const int in = ::open("/dev/null", O_RDONLY);
    if (o < 0 || e < 0 || in < 0 || ::chdir(cwd.c_str()) != 0) ::_exit(125);
    ::dup2(in, 0);
    ::dup2(o, 1);
    ::dup2(e, 2);
#if !defined(__SANITIZE_ADDRESS__)
    // A reader that never stops allocating fails here within the limit, not in the machine.
    const rlimit memory{4ul << 30, 4ul << 30};
    ::setrlimit(RLIMIT_AS, &memory);
#endif
    ::execve(program.c_str(), argv, envp);
    ::_exit(127);
  }

  Exit wait_for(pid_t pid) const {
    const auto deadline =
        std::chrono::steady_clock::now() + std::chrono::duration<double>(timeout_s());
    int status = 0;
    for (;;) {
      const pid_t done = ::waitpid(pid, &status, WNOHANG);
      if (done == pid) break;
      if (std::chrono::steady_clock::now() > deadline) {
        ::kill(-pid, SIGKILL);
        ::kill(pid, SIGKILL);
        ::waitpid(pid, &status, 0);
        return {true, 0, 0};
      }
      std::this_thread::sleep_for(std::chrono::milliseconds(5));
    }
    ::kill(-pid, SIGKILL);  // anything it left running
    if (WIFSIGNALED(status)) return {false, WTERMSIG(status), 0};
    return {false, 0, WEXITSTATUS(status)};
  }

  // This process's environment; under AddressSanitizer with a memory limit for the child (the
  // sanitizer's own, as an address-space limit would stop the sanitizer itself).
  static std::vector<std::string> child_environment() {
    std::vector<std::string> env;
    bool asan = false;
    for (char** e = environ; *e != nullptr; ++e) {
      std::string v = *e;
      if (v.starts_with("ASAN_OPTIONS=")) {
        v += ":rss_limit_mb=4096";
        asan = true;
      }
      env.push_back(v);
    }
    if (!asan) env.emplace_back("ASAN_OPTIONS=rss_limit_mb=4096");
    return env;
  }

  rmpc::fuzz::ScratchDirectory scratch_;
  std::string rmpc_, codegen_;
  double timeout_s_, regression_timeout_s_;
  std::vector<std::string> environment_;
  std::vector<std::pair<std::string_view, std::string>> places_;
};

std::vector<std::string> files_left(const fs::path& dir) {
  std::vector<std::string> left;
  for (const auto& entry : fs::recursive_directory_iterator(dir))
    if (!entry.is_directory()) left.push_back(fs::relative(entry.path(), dir).string());
  return left;
}

std::string fmt_seconds(double s) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%g", s);
  return buf;
}

Verdict judge(const CommandRunner& runner, const Args& resolved) {
  std::string err;
  const Exit e = runner.run(resolved, err);
  std::string command, shape = resolved[0];
  for (const std::string& x : resolved) command += " '" + x + "'";
  // The program and its flags without their values: one symptom per kind of command.
  for (std::size_t i = 1; i < resolved.size(); ++i)
    if (i == 1 || resolved[i].starts_with("--")) shape += " " + resolved[i];
  const auto fail = [&](const std::string& what) {
    throw FuzzFailure(what + " (" + shape.substr(0, 120) + ")\n  command:" + command +
                      "\n  stderr: " + err.substr(0, 600));
  };
  if (e.timed_out)
    fail("still running after " + fmt_seconds(runner.timeout_s()) + " s (killed): a hang");
  if (e.signal != 0)
    fail("killed by signal " + std::to_string(e.signal) + " (" + ::strsignal(e.signal) + ")");
  if (err.find("Sanitizer") != std::string::npos || err.find("runtime error:") != std::string::npos)
    fail("a sanitizer report");
  if (e.code > 2) fail("exit code " + std::to_string(e.code) + ", not 0, 1 or 2");
  if (e.code == 0) return Verdict::kAccepted;
  if (err.find_first_not_of(" \n") == std::string::npos)
    fail("exit code " + std::to_string(e.code) + " without a message");
  if (err.find("bad_alloc") != std::string::npos)
    fail("out of memory (std::bad_alloc), with no limit named");
  if (const auto left = files_left(runner.out_dir()); !left.empty())
    fail("failed (exit " + std::to_string(e.code) + ") but left " + left.front() + " behind");
  return Verdict::kRefused;
}

rmpc::fuzz::FuzzTarget make_target(const rmpc::fuzz::FuzzDriver& driver) {
  auto runner = std::make_shared<const CommandRunner>(driver);
  auto bytes = std::make_shared<const Mutator>(std::vector<std::string>{
      "--scenario examples/scenarios/short.toml 0.25 1e-3 rmpc ssm lag zoh", "x.csv"});
  const double hang_s = std::max(runner->timeout_s(), runner->regression_timeout_s()) + 15.0;
  return {"cli", 20.0,
          [bytes](std::mt19937_64& rng) {
            Args a;
            if (pick(rng, 10) == 0) {
              a = garbage(*bytes, rng);
            } else {
              a = templates()[pick(rng, templates().size())];
              for (std::size_t n = pick(rng, 2) == 0 ? 1 : 2 + pick(rng, 2); n > 0; --n)
                mutate_command(a, *bytes, rng);
            }
            keep_batches_small(a);
            return serialize(a);
          },
          [runner](const std::string& input) {
            const Args a = deserialize(input);
            if (a.empty()) throw FuzzFailure("an empty case");
            return judge(*runner, runner->resolve(a));
          },
          hang_s};
}

}  // namespace

int main(int argc, char** argv) {
  return rmpc::fuzz::fuzz_main(
      argc, argv,
      {"--rmpc", "--codegen", "--scenario", "--arm", "--run", "--timeout", "--regression-timeout"},
      make_target);
}
