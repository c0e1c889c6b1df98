#include "reference_instances.h"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <stdexcept>
#include <string>

namespace rmpc_test {

std::vector<double> reference_instance(int i, const ReferenceInstanceSettings& s) {
  return receding_horizon_step(i, 0, {}, s);
}

std::vector<double> receding_horizon_step(int i, int t, const std::vector<double>& x0,
                                          const ReferenceInstanceSettings& s) {
  if (i < 0 || i >= kReferenceInstances)
    throw std::out_of_range("reference_instance: instance " + std::to_string(i) +
                            " is outside 0 .. 199");
  if (s.horizon < 1) throw std::invalid_argument("reference_instance: horizon below 1");
  auto r = [i](int j) { return static_cast<double>((7919L * i + 104729L * j) % 1000) / 1000.0; };
  if (t < 0) throw std::invalid_argument("receding_horizon_step: negative step");
  if (t > 0 && x0.size() != 4)
    throw std::invalid_argument("receding_horizon_step: x0 needs 4 values");
  std::vector<double> p{-0.8 + 1.0 * r(0), -0.5 + 1.5 * r(1), 0.3 + 2.0 * r(2), -2.0 + 4.0 * r(3)};
  p.push_back(std::clamp(p[3] + 2.0 * r(4) - 1.0, -std::numbers::pi, std::numbers::pi));
  if (t > 0) std::copy(x0.begin(), x0.end(), p.begin());
  const double h = 2.0 + 2.5 * r(5);
  const int k_a = 2 + static_cast<int>(std::floor(10.0 * r(6)));
  const int k_b = std::min(s.horizon - 1, k_a + 8);  // the instance's window, in its own stages
  for (int k = 0; k < s.horizon; ++k)
    p.push_back(k + t >= k_a && k + t <= k_b ? h + s.delta_z : s.floor);
  p.push_back(s.r_eff);
  return p;
}

}  // namespace rmpc_test
