// IpoptOptions: Ipopt's options by name, typed as Ipopt types them, applied in order. Unknown
// names and bad values are reported by Ipopt and raised as std::invalid_argument naming them.
// One value is the project's own: linear_solver "rmpc_ldl" selects the sparse LDL^T of
// sparse_ldl.h (registered as MA27), with MUMPS as the fallback when it fails.
#pragma once

#include <string>
#include <utility>
#include <variant>
#include <vector>

namespace rmpc::solver {

class IpoptOptions {
 public:
  using Value = std::variant<std::string, int, double>;

  IpoptOptions& set(std::string name, std::string value) {
    return put(std::move(name), std::move(value));
  }
  IpoptOptions& set(std::string name, const char* value) {
    return put(std::move(name), std::string(value));
  }
  IpoptOptions& set(std::string name, int value) { return put(std::move(name), value); }
  IpoptOptions& set(std::string name, double value) { return put(std::move(name), value); }
  const std::vector<std::pair<std::string, Value>>& entries() const { return entries_; }

  // The options of the reference problem's contract: tol 1e-8, exact Hessian, MUMPS,
  // max_iter 200, everything else at Ipopt's defaults (output silenced).
  static IpoptOptions reference();
  // The project's tuned options: the reference ones with the sparse LDL^T, which the benchmark
  // shows to be faster without changing the solutions (see the README).
  static IpoptOptions tuned();
  // What a warm start adds on top, for the receding horizon: start from the given primal-dual
  // point, pushed only `push` off the bounds, at the barrier parameter mu_init. The defaults
  // suit a problem that barely changes between steps (the benchmark's); a closed loop whose
  // constraints come and go picks them per solve (RmpcController).
  static IpoptOptions warm_start(double push = 1e-9, double mu_init = 1e-7);

 private:
  IpoptOptions& put(std::string name, Value v) {
    for (auto& e : entries_)
      if (e.first == name) {
        e.second = std::move(v);
        return *this;
      }
    entries_.emplace_back(std::move(name), std::move(v));
    return *this;
  }
  std::vector<std::pair<std::string, Value>> entries_;
};

}  // namespace rmpc::solver
