#include "fuzz_driver.h"

#include <fcntl.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <cctype>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <exception>
#include <fstream>
#include <iterator>
#include <memory>
#include <thread>

#include "mutator.h"

#if defined(__SANITIZE_ADDRESS__)
#define RMPC_FUZZ_HAS_ASAN 1
#elif defined(__has_feature)
#if __has_feature(address_sanitizer)
#define RMPC_FUZZ_HAS_ASAN 1
#endif
#endif
#ifdef RMPC_FUZZ_HAS_ASAN
#include <sanitizer/common_interface_defs.h>
#endif

namespace rmpc::fuzz {
namespace {

using Clock = std::chrono::steady_clock;

// What the crash handler, the sanitizer's death callback and the watchdog print and save about
// the case being run; set before each case, read from a signal handler (so: plain buffers).
struct CurrentCase {
  char banner[2048] = "no case running\n";
  char dump_path[1024] = "";
  const char* input = nullptr;
  std::size_t input_size = 0;
  std::atomic<bool> active{false};
  std::atomic<std::int64_t> started_ns{0};
};
CurrentCase g_case;
bool g_replaying_regression = false;

void write_all(int fd, const char* data, std::size_t n) {
  while (n > 0) {
    const ssize_t w = ::write(fd, data, n);
    if (w <= 0) return;
    data += w;
    n -= static_cast<std::size_t>(w);
  }
}

// Async-signal-safe: names the case on stderr and saves its input.
void report_current_case(const char* what) {
  write_all(2, what, std::strlen(what));
  write_all(2, g_case.banner, std::strlen(g_case.banner));
  if (g_case.input != nullptr && g_case.dump_path[0] != '\0') {
    const int fd = ::open(g_case.dump_path, O_WRONLY | O_CREAT | O_TRUNC, 0644);
    if (fd >= 0) {
      write_all(fd, g_case.input, g_case.input_size);
      ::close(fd);
    }
  }
}

void on_fatal_signal(int sig) {
  report_current_case("\nfuzz: the program died on a signal in this case:\n");
  ::signal(sig, SIG_DFL);
  ::raise(sig);
}

#ifdef RMPC_FUZZ_HAS_ASAN
void on_sanitizer_death() {
  report_current_case("\nfuzz: the sanitizer stopped this case:\n");
}
#endif

void install_crash_reporting() {
  for (int sig : {SIGSEGV, SIGBUS, SIGABRT, SIGFPE, SIGILL}) ::signal(sig, on_fatal_signal);
#ifdef RMPC_FUZZ_HAS_ASAN
  __sanitizer_set_death_callback(on_sanitizer_death);
#endif
}

std::int64_t now_ns() {
  return std::chrono::duration_cast<std::chrono::nanoseconds>(Clock::now().time_since_epoch())
      .count();
}

// Aborts the program when one case runs longer than `hang_s`.
class Watchdog {
 public:
  explicit Watchdog(double hang_s)
      : limit_ns_(static_cast<std::int64_t>(hang_s * 1e9)), thread_([this] { watch(); }) {}
  ~Watchdog() {
    stop_ = true;
    thread_.join();
  }
  Watchdog(const Watchdog&) = delete;
  Watchdog& operator=(const Watchdog&) = delete;

 private:
  void watch() const {
    while (!stop_) {
      std::this_thread::sleep_for(std::chrono::milliseconds(50));
      if (g_case.active && now_ns() - g_case.started_ns > limit_ns_) {
        char what[128];
        std::snprintf(what, sizeof what, "\nfuzz: HANG: this case ran longer than %.1f s:\n",
                      static_cast<double>(limit_ns_) * 1e-9);
        report_current_case(what);
        ::signal(SIGABRT, SIG_DFL);
        std::abort();
      }
    }
  }
  std::int64_t limit_ns_;
  std::atomic<bool> stop_{false};
  std::thread thread_;
};

// Runs one input in a child process with an alarm as hang limit, so that a regression that
// crashes or hangs is reported and the others still run. Returns the verdict, or the failure.
struct Isolated {
  std::optional<Verdict> verdict;
  std::string failure;
};

Isolated run_isolated(const FuzzTarget& target, const std::string& input, double hang_s) {
  int fds[2];
  if (::pipe(fds) != 0) throw std::runtime_error("pipe failed");
  std::fflush(stdout);
  std::fflush(stderr);
  const pid_t pid = ::fork();
  if (pid < 0) throw std::runtime_error("fork failed");
  if (pid == 0) {
    ::close(fds[0]);
    ::alarm(static_cast<unsigned>(std::ceil(hang_s)));
    std::string reply;
    try {
      reply = target.run(input) == Verdict::kAccepted ? "A" : "R";
    } catch (const FuzzFailure& e) {
      reply = std::string("F") + e.what();
    } catch (const std::exception& e) {
      reply = std::string("Fan undocumented exception escaped: ") + e.what();
    } catch (...) {
      reply = "Fa non-std exception escaped";
    }
    write_all(fds[1], reply.data(), reply.size());
    ::_exit(0);
  }
  ::close(fds[1]);
  std::string reply;
  char buf[4096];
  for (ssize_t n; (n = ::read(fds[0], buf, sizeof buf)) > 0;)
    reply.append(buf, static_cast<std::size_t>(n));
  ::close(fds[0]);
  int status = 0;
  ::waitpid(pid, &status, 0);
  if (WIFSIGNALED(status) && WTERMSIG(status) == SIGALRM)
    return {std::nullopt, "HANG: ran longer than " + std::to_string(hang_s) + " s"};
  if (WIFSIGNALED(status))
    return {std::nullopt, std::string("died on signal ") + ::strsignal(WTERMSIG(status))};
  if (reply.empty())
    return {std::nullopt, "died with exit code " + std::to_string(WEXITSTATUS(status)) +
                              " (a sanitizer report?)"};
  if (reply[0] == 'F') return {std::nullopt, reply.substr(1)};
  return {reply[0] == 'A' ? Verdict::kAccepted : Verdict::kRefused, ""};
}

std::uint64_t parse_u64(std::string_view flag, const std::string& v) {
  std::size_t used = 0;
  unsigned long long x = 0;
  try {
    x = std::stoull(v, &used);
  } catch (const std::exception&) {
    used = 0;
  }
  if (used != v.size() || v.empty() || v[0] == '-')
    throw std::invalid_argument(std::string(flag) + " '" + v + "' is not an unsigned integer");
  return x;
}

double parse_seconds(std::string_view flag, const std::string& v) {
  std::size_t used = 0;
  double x = 0.0;
  try {
    x = std::stod(v, &used);
  } catch (const std::exception&) {
    used = 0;
  }
  if (used != v.size() || !(x > 0.0 && x < 1e7))
    throw std::invalid_argument(std::string(flag) + " '" + v + "' is not a number of seconds");
  return x;
}

std::string quoted_command(int argc, char** argv) {
  std::string s;
  for (int i = 0; i < argc; ++i) {
    if (i > 0) s += ' ';
    const std::string_view a = argv[i];
    const bool plain = !a.empty() && a.find_first_of(" '\"\\$") == std::string_view::npos;
    s += plain ? std::string(a) : "'" + std::string(a) + "'";
  }
  return s;
}

// A kind of failure: its message without the values ("accepted an arm: arm.link_lengths"), the
// first case that showed it and how many did.
struct Symptom {
  std::string first_case;
  std::uint64_t count = 0;
};

std::string symptom_of(const std::string& failure) {
  std::string s;
  bool quoted = false;
  for (char c : failure.substr(0, std::min(failure.find(" = "), failure.find('\n')))) {
    if (c == '\'') quoted = !quoted;
    if (!quoted && std::isdigit(static_cast<unsigned char>(c)) == 0) s += c;
  }
  return s.substr(0, 160);
}

struct Tally {
  std::uint64_t tried = 0, refused = 0, accepted = 0, failed = 0;
};

}  // namespace

bool replaying_regression() {
  return g_replaying_regression;
}

std::mt19937_64 case_rng(std::uint64_t seed, std::uint64_t index) {
  std::seed_seq seq{static_cast<std::uint32_t>(seed), static_cast<std::uint32_t>(seed >> 32),
                    static_cast<std::uint32_t>(index), static_cast<std::uint32_t>(index >> 32)};
  return std::mt19937_64(seq);
}

std::string read_bytes(const std::filesystem::path& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw std::runtime_error(path.string() + ": cannot open");
  return std::string(std::istreambuf_iterator<char>(in), {});
}

void write_bytes(const std::filesystem::path& path, std::string_view bytes) {
  std::ofstream out(path, std::ios::binary | std::ios::trunc);
  out.write(bytes.data(), static_cast<std::streamsize>(bytes.size()));
  if (!out.flush()) throw std::runtime_error(path.string() + ": cannot write");
}

FuzzDriver::FuzzDriver(int argc, char** argv, const std::vector<std::string_view>& extra_flags)
    : program_(quoted_command(argc, argv)) {
  FuzzOptions& o = options_;
  if (const char* b = std::getenv("RMPC_FUZZ_BUDGET"); b != nullptr && *b != '\0')
    o.budget_s = parse_seconds("$RMPC_FUZZ_BUDGET", b);
  for (int i = 1; i < argc; ++i) {
    const std::string_view flag = argv[i];
    if (i + 1 >= argc) throw std::invalid_argument(std::string(flag) + " needs a value");
    const std::string v = argv[++i];
    if (flag == "--seed")
      o.seed = parse_u64(flag, v);
    else if (flag == "--cases")
      o.cases = parse_u64(flag, v);
    else if (flag == "--budget")
      o.budget_s = parse_seconds(flag, v);
    else if (flag == "--default-budget")
      o.default_budget_s = parse_seconds(flag, v);
    else if (flag == "--hang")
      o.hang_s = parse_seconds(flag, v);
    else if (flag == "--case")
      o.only_case = parse_u64(flag, v);
    else if (flag == "--dump")
      o.dump = v;
    else if (flag == "--input")
      o.input = v;
    else if (flag == "--regressions")
      o.regressions.emplace_back(v);
    else if (flag == "--corpus")
      o.corpus.emplace_back(v);
    else if (flag == "--findings")
      o.findings = v;
    else if (std::find(extra_flags.begin(), extra_flags.end(), flag) != extra_flags.end())
      o.extra[std::string(flag)] = v;
    else
      throw std::invalid_argument("unknown argument '" + std::string(flag) + "'");
  }
}

std::string FuzzDriver::extra(std::string_view flag) const {
  const auto it = options_.extra.find(flag);
  if (it != options_.extra.end()) return it->second;
  std::string env = "RMPC_FUZZ_";
  for (char c : flag.substr(flag.find_first_not_of('-')))
    env += c == '-' ? '_' : static_cast<char>(std::toupper(static_cast<unsigned char>(c)));
  if (const char* v = std::getenv(env.c_str()); v != nullptr && *v != '\0') return v;
  throw std::invalid_argument(std::string(flag) + " (or $" + env + ") is required");
}

std::function<std::string(std::mt19937_64&)> FuzzDriver::corpus_mutator() const {
  if (options_.corpus.empty())
    return [](std::mt19937_64&) -> std::string {
      throw std::invalid_argument("no --corpus FILE to mutate");
    };
  std::vector<std::string> corpus;
  for (const auto& p : options_.corpus) corpus.push_back(read_bytes(p));
  auto mutator = std::make_shared<const Mutator>(std::move(corpus));
  return [mutator](std::mt19937_64& rng) { return mutator->mutate(rng); };
}

void require_located(std::string_view message, std::string_view file) {
  if (file.empty() || message.substr(0, file.size()) != file ||
      message.substr(file.size(), 1) != ":" || message.size() < file.size() + 3)
    throw FuzzFailure("the error does not start with '" + std::string(file) +
                      ":': " + std::string(message));
}

int run_libfuzzer_input(const FuzzTarget& target, const std::uint8_t* data, std::size_t size) {
  const std::string input(reinterpret_cast<const char*>(data), size);
  try {
    target.run(input);
    return 0;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "fuzz_%s: %s\n", target.name.c_str(), e.what());
  } catch (...) {
    std::fprintf(stderr, "fuzz_%s: a non-std exception escaped\n", target.name.c_str());
  }
  std::abort();
}

namespace {

// One run of a fuzz program: its target, counts and the symptoms seen.
class Session {
 public:
  Session(const FuzzOptions& o, const FuzzTarget& target, std::string program)
      : o_(o),
        target_(target),
        tag_("fuzz_" + target.name),
        program_(std::move(program)),
        hang_s_(std::max(o.hang_s, target.min_hang_s)),
        watchdog_(hang_s_) {
    install_crash_reporting();
    std::error_code ec;
    std::filesystem::create_directories(o.findings, ec);
  }

  int replay_input(const std::filesystem::path& file) {
    const bool failed = run_one(cases_, read_bytes(file), file.string(), file, true);
    std::printf("%s: %s: %s\n", tag_.c_str(), file.c_str(), verdict_of(cases_));
    return failed ? 1 : 0;
  }

  int replay_case(std::uint64_t k) {
    std::mt19937_64 rng = case_rng(o_.seed, k);
    const std::string input = target_.generate(rng);
    if (!o_.dump.empty()) write_bytes(o_.dump, input);
    const bool failed = run_one(cases_, input, case_label(k), case_file(k), false);
    std::printf("%s: %s (%zu bytes%s%s): %s\n", tag_.c_str(), case_label(k).c_str(), input.size(),
                o_.dump.empty() ? "" : ", written to ", o_.dump.c_str(), verdict_of(cases_));
    return failed ? 1 : 0;
  }

  // The regression files, then the generated cases within the budget.
  int run_all() {
    std::printf("%s: replay one case with: %s --case K --dump FILE\n", tag_.c_str(),
                program_.c_str());
    for (const auto& dir : o_.regressions)
      for (const auto& f : regression_files(dir))
        run_one(replayed_, read_bytes(f), "regression " + f.string(), f, true);
    symptoms_.clear();  // the regressions' are all printed above
    const double budget =
        o_.budget_s.value_or(o_.default_budget_s.value_or(target_.default_budget_s));
    const auto start = Clock::now();
    for (std::uint64_t k = 0; k < o_.cases; ++k) {
      if (std::chrono::duration<double>(Clock::now() - start).count() > budget) break;
      std::mt19937_64 rng = case_rng(o_.seed, k);
      run_one(cases_, target_.generate(rng), case_label(k), case_file(k), false);
    }
    print_summary(std::chrono::duration<double>(Clock::now() - start).count(), budget);
    return cases_.failed + replayed_.failed == 0 ? 0 : 1;
  }

 private:
  static std::vector<std::filesystem::path> regression_files(const std::filesystem::path& dir) {
    std::vector<std::filesystem::path> files;
    for (const auto& entry : std::filesystem::directory_iterator(dir))
      if (entry.is_regular_file() && entry.path().filename().string()[0] != '.')
        files.push_back(entry.path());
    std::sort(files.begin(), files.end());
    return files;
  }

  std::string case_label(std::uint64_t k) const {
    return "seed " + std::to_string(o_.seed) + " case " + std::to_string(k);
  }
  std::filesystem::path case_file(std::uint64_t k) const {
    return o_.findings / (tag_ + "-seed" + std::to_string(o_.seed) + "-case" + std::to_string(k));
  }
  static const char* verdict_of(const Tally& t) {
    return t.failed ? "FAILED" : t.refused ? "refused cleanly" : "accepted";
  }

  // Names the case for the crash handler and the watchdog.
  void announce(const std::string& input, const std::string& label,
                const std::filesystem::path& save_as, bool regression) {
    std::snprintf(g_case.banner, sizeof g_case.banner, "  %s: %s\n  input %s %s\n", tag_.c_str(),
                  label.c_str(), regression ? "in" : "saved as", save_as.c_str());
    // A regression file is where it is; only a generated case is saved.
    std::snprintf(g_case.dump_path, sizeof g_case.dump_path, "%s",
                  regression ? "" : save_as.c_str());
    g_case.input = input.data();
    g_case.input_size = input.size();
    g_case.started_ns = now_ns();
    g_case.active = !regression;  // a regression's child process has its own alarm
  }

  // The failure of one input, empty when there is none.
  std::string execute(const std::string& input, bool regression, Verdict& verdict) const {
    if (regression) {
      g_replaying_regression = true;
      const Isolated r = run_isolated(target_, input, hang_s_);
      g_replaying_regression = false;
      if (r.verdict == Verdict::kAccepted)
        return "accepted, but a regression input must be refused";
      return r.failure;
    }
    try {
      verdict = target_.run(input);
      return "";
    } catch (const FuzzFailure& e) {
      return e.what();
    } catch (const std::exception& e) {
      return std::string("an undocumented exception escaped: ") + e.what();
    } catch (...) {
      return "a non-std exception escaped";
    }
  }

  // Runs one input and counts it in `tally`; returns whether it failed, after reporting it.
  bool run_one(Tally& tally, const std::string& input, const std::string& label,
               const std::filesystem::path& save_as, bool regression) {
    announce(input, label, save_as, regression);
    Verdict verdict = Verdict::kRefused;
    const std::string failure = execute(input, regression, verdict);
    g_case.active = false;
    g_case.input = nullptr;
    ++tally.tried;
    if (failure.empty()) {
      ++(verdict == Verdict::kAccepted ? tally.accepted : tally.refused);
      return false;
    }
    ++tally.failed;
    // Every failing regression and the first case of each symptom are printed; the rest counted.
    auto [it, first] = symptoms_.try_emplace(symptom_of(failure), Symptom{label, 0});
    ++it->second.count;
    if ((first && symptoms_.size() <= 40) || regression) {
      std::printf("FAIL %s: %s\n  %s\n", tag_.c_str(), label.c_str(), failure.c_str());
      if (!regression) {
        write_bytes(save_as, input);
        std::printf("  input saved as %s\n", save_as.c_str());
      }
    }
    std::fflush(stdout);
    return true;
  }

  void print_summary(double elapsed, double budget) const {
    const auto u = [](std::uint64_t x) { return static_cast<unsigned long long>(x); };
    std::printf(
        "%s: %llu regression files, %llu failed; seed %llu: %llu mutated inputs in %.1f s "
        "(budget %.0f s, at most %llu): %llu refused cleanly, %llu accepted, %llu failed\n",
        tag_.c_str(), u(replayed_.tried), u(replayed_.failed), u(o_.seed), u(cases_.tried), elapsed,
        budget, u(o_.cases), u(cases_.refused), u(cases_.accepted), u(cases_.failed));
    for (const auto& [symptom, seen] : symptoms_)
      std::printf("  %6llu x %s (first: %s)\n", u(seen.count), symptom.c_str(),
                  seen.first_case.c_str());
  }

  const FuzzOptions& o_;
  const FuzzTarget& target_;
  std::string tag_, program_;
  double hang_s_;
  Watchdog watchdog_;
  Tally cases_, replayed_;
  std::map<std::string, Symptom> symptoms_;
};

}  // namespace

int FuzzDriver::run(const FuzzTarget& target) {
  Session session(options_, target, program_);
  if (options_.input) return session.replay_input(*options_.input);
  if (options_.only_case) return session.replay_case(*options_.only_case);
  return session.run_all();
}

int fuzz_main(int argc, char** argv, const std::vector<std::string_view>& extra_flags,
              const std::function<FuzzTarget(const FuzzDriver&)>& make_target) {
  try {
    FuzzDriver driver(argc, argv, extra_flags);
    const FuzzTarget target = make_target(driver);
    return driver.run(target);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "%s: %s\n", argc > 0 ? argv[0] : "fuzz", e.what());
    return 2;
  }
}

}  // namespace rmpc::fuzz
