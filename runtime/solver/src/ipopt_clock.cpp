// Ipopt's CPU clocks, read less often. Ipopt 3.11 times every task of every iteration (about 100
// TimedTask starts and ends per iteration, each reading Ipopt::CpuTime and Ipopt::SysTime), with
// no option to turn it off, and both read getrusage: a system call of 1.1 to 1.4 us on this
// virtual machine, 2.6 ms of a 6 ms solve of the reference problem. libipopt calls them through
// its PLT, so these definitions in the program take their place (the linker keeps this file; see
// CMakeLists.txt). They read getrusage at most once per kRefresh of wall-clock time (the
// monotonic clock costs 30 ns through the vDSO) and otherwise return the last reading: Ipopt's
// CPU time lags by at most kRefresh per thread, which max_cpu_time checks (once per iteration)
// never notice, and only the timing statistics, which nothing prints, lose resolution.
#include <sys/resource.h>

#include <IpUtils.hpp>
#include <chrono>

namespace Ipopt {
namespace {

constexpr std::chrono::microseconds kRefresh{100};

struct Reading {
  std::chrono::steady_clock::time_point at{};
  bool valid = false;
  double user = 0.0, system = 0.0;
};

double seconds(const timeval& t) {
  return static_cast<double>(t.tv_sec) + 1e-6 * static_cast<double>(t.tv_usec);
}

const Reading& current() {
  thread_local Reading r;
  const auto now = std::chrono::steady_clock::now();
  if (!r.valid || now - r.at >= kRefresh) {
    rusage u{};
    getrusage(RUSAGE_SELF, &u);
    r = {now, true, seconds(u.ru_utime), seconds(u.ru_stime)};
  }
  return r;
}

}  // namespace

// The same meanings as Ipopt's own (IpUtils.cpp): user and system CPU seconds of the process.
Number CpuTime() {
  return current().user;
}
Number SysTime() {
  return current().system;
}

}  // namespace Ipopt
