// firmware_qemu_test: the firmware example (examples/firmware) cross-compiled with
// arm-none-eabi-gcc for a Cortex-M4F, run bare-metal under qemu-system-arm (mps2-an386,
// semihosting), and compared with the same main.c built for the host: every printed number to
// 1e-12 relative in double and 1e-5 in float, each with an absolute floor of the same size (for
// values that cancel to about zero). The N = 20 solver package is also compiled for the target at
// -Os and -O2, double and float, with -std=c99 -Wall -Wextra -Wpedantic -Werror. The horizon-loop
// form of the package (rmpc-codegen --loop) runs on QEMU too and is compared with the host's
// straight-line results, to the same tolerances.
//
// Exit status 77 (CTest: skipped) when arm-none-eabi-gcc, newlib or qemu-system-arm is missing;
// `bash tools/install-deps.sh` installs them.
#include <sys/wait.h>
#include <unistd.h>

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#ifndef RMPC_FIRMWARE_SOURCE_DIR
#error "RMPC_FIRMWARE_SOURCE_DIR (examples/firmware) must be defined"
#endif
#ifndef RMPC_FIRMWARE_BINARY_DIR
#error "RMPC_FIRMWARE_BINARY_DIR (the generated C) must be defined"
#endif
#ifndef RMPC_TEST_GCC
#define RMPC_TEST_GCC ""
#endif

namespace {

namespace fs = std::filesystem;
constexpr int kSkip = 77;
const char* const kCpu = "-mcpu=cortex-m4 -mthumb -mfloat-abi=hard -mfpu=fpv4-sp-d16";
const char* const kWarnings = "-std=c99 -Wall -Wextra -Wpedantic -Werror";

// The program's full path from PATH, or empty.
std::string find_program(const std::string& name) {
  const char* path = std::getenv("PATH");
  std::stringstream dirs(path ? path : "");
  for (std::string dir; std::getline(dirs, dir, ':');) {
    if (dir.empty()) continue;
    const fs::path p = fs::path(dir) / name;
    std::error_code ec;
    if (fs::is_regular_file(p, ec) && access(p.c_str(), X_OK) == 0) return p.string();
  }
  return "";
}

std::string quote(const fs::path& p) {
  return "'" + p.string() + "'";
}

int run(const std::string& command) {
  std::printf("+ %s\n", command.c_str());
  std::fflush(stdout);
  const int status = std::system(command.c_str());
  if (status == -1) return -1;
  return WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
}

struct Line {
  std::string name;
  int index = 0;
  double value = 0.0;
};

std::vector<Line> read_output(const fs::path& file, bool& done) {
  std::ifstream in(file);
  std::vector<Line> lines;
  done = false;
  for (std::string text; std::getline(in, text);) {
    std::istringstream s(text);
    Line l;
    if ((s >> l.name) && l.name == "done") {
      done = true;
      continue;
    }
    std::string value;
    if (!(s >> l.index >> value)) {
      std::printf("  unparsable line in %s: '%s'\n", file.c_str(), text.c_str());
      continue;
    }
    l.value = std::strtod(value.c_str(), nullptr);
    lines.push_back(l);
  }
  return lines;
}

// Compares target against host: |t - h| <= tol * max(|h|, 1). Returns the number of failures.
int compare(const fs::path& target_file, const fs::path& host_file, double tol, const char* what) {
  bool target_done = false, host_done = false;
  const auto t = read_output(target_file, target_done);
  const auto h = read_output(host_file, host_done);
  if (!target_done || !host_done || t.size() != h.size() || t.empty()) {
    std::printf("FAIL %s: %zu values from the target (%s), %zu from the host (%s)\n", what,
                t.size(), target_done ? "complete" : "incomplete", h.size(),
                host_done ? "complete" : "incomplete");
    return 1;
  }
  int failures = 0, differ = 0;
  double worst = 0.0;
  std::size_t worst_at = 0;
  for (std::size_t i = 0; i < t.size(); ++i) {
    if (t[i].name != h[i].name || t[i].index != h[i].index) {
      std::printf("FAIL %s: line %zu is %s %d on the target, %s %d on the host\n", what, i + 1,
                  t[i].name.c_str(), t[i].index, h[i].name.c_str(), h[i].index);
      return failures + 1;
    }
    const double err = std::fabs(t[i].value - h[i].value) / std::fmax(std::fabs(h[i].value), 1.0);
    if (!(err <= tol) || std::isnan(t[i].value) != std::isnan(h[i].value)) {
      if (++failures <= 10)
        std::printf("FAIL %s: %s[%d] = %.17g on the target, %.17g on the host\n", what,
                    t[i].name.c_str(), t[i].index, t[i].value, h[i].value);
    }
    if (t[i].value != h[i].value) ++differ;
    if (err > worst) worst = err, worst_at = i;
  }
  std::printf("%s: %zu values, %d differ, max |t-h|/max(|h|,1) = %.3g (%s[%d]), tolerance %g: %s\n",
              what, t.size(), differ, worst, t[worst_at].name.c_str(), t[worst_at].index, tol,
              failures ? "FAIL" : "ok");
  return failures;
}

}  // namespace

// The test's steps in order (find the tools, build, run on the target and on the host, compare),
// read top to bottom.
int main() {  // NOLINT(readability-function-size)
  const std::string cross = find_program("arm-none-eabi-gcc");
  const std::string qemu = find_program("qemu-system-arm");
  const std::string timeout = find_program("timeout");
  std::string host = RMPC_TEST_GCC;
  if (host.empty()) host = find_program("gcc");
  if (cross.empty() || qemu.empty() || timeout.empty()) {
    std::printf(
        "firmware_qemu_test: SKIPPED: %s not found; install the Arm cross tools with "
        "`sudo bash tools/install-deps.sh` (gcc-arm-none-eabi, libnewlib-arm-none-eabi, "
        "qemu-system-arm)\n",
        cross.empty()  ? "arm-none-eabi-gcc"
        : qemu.empty() ? "qemu-system-arm"
                       : "timeout");
    return kSkip;
  }
  if (host.empty()) {
    std::printf("firmware_qemu_test: SKIPPED: no host gcc found\n");
    return kSkip;
  }
  const fs::path src = RMPC_FIRMWARE_SOURCE_DIR, gen = RMPC_FIRMWARE_BINARY_DIR;
  const fs::path scratch =
      fs::temp_directory_path() / ("rmpc_firmware_" + std::to_string(getpid()));
  fs::remove_all(scratch);
  fs::create_directories(scratch);
  // newlib is a separate package from the compiler: without it there is no <math.h>.
  {
    const fs::path probe = scratch / "probe.c";
    std::ofstream(probe) << "#include <math.h>\ndouble f(double x) { return sqrt(x); }\n";
    if (run(cross + " " + kCpu + " -c " + quote(probe) + " -o " + quote(scratch / "probe.o") +
            " 2> " + quote(scratch / "probe.log")) != 0) {
      std::printf(
          "firmware_qemu_test: SKIPPED: arm-none-eabi-gcc cannot compile against newlib; install "
          "libnewlib-arm-none-eabi (`sudo bash tools/install-deps.sh`)\n");
      fs::remove_all(scratch);
      return kSkip;
    }
  }

  int failures = 0;
  struct Build {
    std::string dir;  // under RMPC_FIRMWARE_BINARY_DIR
    bool single;
    std::string host;  // the build whose host output it is compared with
  };
  // The straight-line packages against their own host build; the horizon-loop packages
  // (rmpc-codegen --loop) on QEMU against the straight-line package on the host.
  const Build builds[] = {{"double", false, "double"},
                          {"float", true, "float"},
                          {"loop-double", false, "double"},
                          {"loop-float", true, "float"}};
  for (const Build& b : builds) {
    const std::string real = b.dir;
    const bool single = b.single;
    const std::string def = single ? " -DREAL_FLOAT" : "";
    const fs::path dir = gen / real;
    const std::string c_files = quote(dir / "firmware_kinematics.c") + " " +
                                quote(dir / "default_arm_n20.c") + " " + quote(src / "main.c");
    const std::string inc = " -I" + quote(dir) + " ";

    // The packages alone, as firmware would compile them.
    for (const char* opt : {"-Os", "-O2"})
      for (const char* file : {"default_arm_n20.c", "firmware_kinematics.c"})
        if (run(cross + " " + kCpu + " " + opt + " " + kWarnings + inc + " -c " +
                quote(dir / file) + " -o " + quote(scratch / (real + opt + file + ".o"))) != 0) {
          std::printf("FAIL %s %s %s: does not compile for the target\n", file, real.c_str(), opt);
          ++failures;
        }

    const fs::path elf = scratch / (real + ".elf"), exe = scratch / (real + "_host");
    const fs::path target_out = scratch / (real + "_qemu.txt"),
                   host_out = scratch / (b.host + "_host.txt");
    if (run(cross + " " + kCpu + " -O2 " + kWarnings + def + inc +
            "--specs=nano.specs --specs=rdimon.specs -u _printf_float -nostartfiles -T " +
            quote(src / "mps2-an386.ld") +
            " -ffunction-sections -fdata-sections -Wl,--gc-sections " + quote(src / "startup.S") +
            " " + c_files + " -lm -o " + quote(elf)) != 0) {
      std::printf("FAIL firmware (%s): cross build\n", real.c_str());
      ++failures;
      continue;
    }
    const int q = run(timeout + " 60 " + qemu +
                      " -M mps2-an386 -cpu cortex-m4 -nographic -semihosting-config "
                      "enable=on,target=native -kernel " +
                      quote(elf) + " > " + quote(target_out));
    if (q != 0) {
      std::printf("FAIL firmware (%s): QEMU exited with status %d%s\n", real.c_str(), q,
                  q == 124 ? " (timeout)" : "");
      ++failures;
      continue;
    }
    if (b.host == b.dir &&
        (run(host + " -O2 " + kWarnings + def + inc + c_files + " -lm -o " + quote(exe)) != 0 ||
         run(quote(exe) + " > " + quote(host_out)) != 0)) {
      std::printf("FAIL firmware (%s): host build or run\n", real.c_str());
      ++failures;
      continue;
    }
    const std::string what = "QEMU " + b.dir + " vs host " + b.host;
    failures += compare(target_out, host_out, single ? 1e-5 : 1e-12, what.c_str());
  }
  if (failures == 0)
    fs::remove_all(scratch);
  else
    std::printf("firmware_qemu_test: kept %s\n", scratch.c_str());
  std::printf("firmware_qemu_test: %s\n", failures ? "FAILED" : "passed");
  return failures ? 1 : 0;
}
