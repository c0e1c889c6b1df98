// FuzzDriver: the loop shared by the fuzz programs. It replays the regression files, then runs
// a fixed number of generated cases from a fixed seed within a time budget, and fails on a case
// that the target reports as a failure, on an exception that escapes the target (only the
// parser's documented errors may), and on a case that runs longer than the hang limit (a
// watchdog aborts the program naming the case). A crash or sanitizer report kills the program;
// the case is named first. Case K of seed S is the same input everywhere and can be replayed
// alone: `fuzz_x --seed S --case K --dump FILE`.
//
// Options: --seed S, --cases N, --budget SECONDS (else $RMPC_FUZZ_BUDGET, else --default-budget,
// else the target's), --hang SECONDS, --case K, --dump FILE, --input FILE (run one file, which
// must be refused like a regression), --regressions DIR, --corpus FILE, --findings DIR (failing
// inputs are written there), and the target's own --flag VALUE pairs.
#pragma once

#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <functional>
#include <map>
#include <optional>
#include <random>
#include <stdexcept>
#include <string>
#include <string_view>
#include <vector>

namespace rmpc::fuzz {

enum class Verdict { kAccepted, kRefused };

// What a target throws when a case shows a bug (e.g. an error that does not name the file).
struct FuzzFailure : std::runtime_error {
  using std::runtime_error::runtime_error;
};

struct FuzzOptions {
  std::uint64_t seed = 13;
  std::uint64_t cases = 1000000;
  std::optional<double> budget_s;          // --budget, else $RMPC_FUZZ_BUDGET
  std::optional<double> default_budget_s;  // when neither is given; else the target's
  double hang_s = 5.0;
  std::optional<std::uint64_t> only_case;
  std::filesystem::path dump;
  std::optional<std::filesystem::path> input;
  std::vector<std::filesystem::path> regressions, corpus;
  std::filesystem::path findings = "fuzz-findings";
  std::map<std::string, std::string, std::less<>> extra;  // the target's flags, e.g. "--rmpc"
};

struct FuzzTarget {
  std::string name;  // e.g. "arm_config"
  double default_budget_s = 15.0;
  // The input of one case, from its own generator.
  std::function<std::string(std::mt19937_64&)> generate;
  // Runs one input: kRefused when the parser refused it cleanly, kAccepted when it took it;
  // throws FuzzFailure (or lets a wrong exception escape) on a bug.
  std::function<Verdict(const std::string&)> run;
  // The least hang limit (a target that runs processes with their own time limit needs more).
  double min_hang_s = 0.0;
};

class FuzzDriver {
 public:
  // Reads the options; `extra_flags` are the target's own flags that take a value.
  // Throws std::invalid_argument on a bad command line.
  FuzzDriver(int argc, char** argv, const std::vector<std::string_view>& extra_flags);

  const FuzzOptions& options() const { return options_; }
  // The target's flag --some-flag, else $RMPC_FUZZ_SOME_FLAG (how libFuzzer targets get them);
  // throws std::invalid_argument naming both when neither is set.
  std::string extra(std::string_view flag) const;
  // A generator of mutated copies of the --corpus files (read now; throws naming a file that
  // cannot be read); with no corpus, one that throws when asked for an input.
  std::function<std::string(std::mt19937_64&)> corpus_mutator() const;

  // Runs everything the options ask for; returns the exit code (0 when nothing failed).
  int run(const FuzzTarget& target);

 private:
  FuzzOptions options_;
  std::string program_;
};

// Whether the input being run is a regression file (a target may give those a shorter time
// limit: once fixed, each is refused up front).
bool replaying_regression();

// Throws FuzzFailure unless `message` locates the problem: starts with "<file>:" and says more.
void require_located(std::string_view message, std::string_view file);

// LLVMFuzzerTestOneInput's body: runs the input and aborts (which libFuzzer reports, with the
// input) on a failure.
int run_libfuzzer_input(const FuzzTarget& target, const std::uint8_t* data, std::size_t size);

// The generator of case `index` of `seed` (std::seed_seq, whose algorithm the standard fixes).
std::mt19937_64 case_rng(std::uint64_t seed, std::uint64_t index);

// The whole text of a file (binary), or throws std::runtime_error naming it.
std::string read_bytes(const std::filesystem::path& path);
void write_bytes(const std::filesystem::path& path, std::string_view bytes);

// `main` of a fuzz program: builds the target from the driver and runs it.
int fuzz_main(int argc, char** argv, const std::vector<std::string_view>& extra_flags,
              const std::function<FuzzTarget(const FuzzDriver&)>& make_target);

}  // namespace rmpc::fuzz

// A fuzz program's entry point: libFuzzer's LLVMFuzzerTestOneInput when built for it
// (RMPC_LIBFUZZER), else a main that runs fuzz_main with the program's extra flags.
#ifdef RMPC_LIBFUZZER_TARGET
#define RMPC_FUZZ_ENTRY(make_target, ...)                                             \
  extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) { \
    static const rmpc::fuzz::FuzzTarget target =                                      \
        make_target(rmpc::fuzz::FuzzDriver(0, nullptr, {}));                          \
    return rmpc::fuzz::run_libfuzzer_input(target, data, size);                       \
  }
#else
#define RMPC_FUZZ_ENTRY(make_target, ...)                                 \
  int main(int argc, char** argv) {                                       \
    return rmpc::fuzz::fuzz_main(argc, argv, {__VA_ARGS__}, make_target); \
  }
#endif
