// Ipopt's CPU clocks, read less often. Ipopt times every task of every iteration (about 100
// TimedTask starts and ends per iteration, each reading Ipopt::CpuTime and Ipopt::SysTime), with
// no option to turn it off, and both read getrusage, a system call: a sizeable share of a small
// solve (docs/decisions.md, "Ipopt's CPU clocks"). libipopt calls them through its PLT, so these
// definitions in the program take their place (the linker keeps this file; see CMakeLists.txt).
// They read getrusage once per kRefresh calls (about a third of an iteration) and otherwise
// return the last reading: counting calls, not time, because reading even a cheap clock at
// this rate costs a visible share too. Ipopt's CPU time then lags by less than an iteration,
// which its max_cpu_time check (once per iteration) and its timing statistics, which nothing
// prints, can afford; the solver's own time limit is wall-clock (NlpSolver::set_time_limit).
#include <sys/resource.h>

#include <IpUtils.hpp>

namespace Ipopt {
namespace {

constexpr unsigned kRefresh = 64;

struct Reading {
  unsigned calls = 0;  // every kRefresh-th call, the first included, reads getrusage
  double user = 0.0, system = 0.0;
};

double seconds(const timeval& t) {
  return static_cast<double>(t.tv_sec) + 1e-6 * static_cast<double>(t.tv_usec);
}

const Reading& current() {
  thread_local Reading r;
  if (r.calls++ % kRefresh == 0) {
    rusage u{};
    getrusage(RUSAGE_SELF, &u);
    r.user = seconds(u.ru_utime);
    r.system = seconds(u.ru_stime);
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
