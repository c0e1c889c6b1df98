// Seeded random expressions for property tests of differentiation and the interpreter.
// Every construction is finite and smooth for moderate inputs (domains are made safe by
// construction: log(1 + u^2), asin(0.9 tanh u), powers of positive bases, ...), except the
// deliberate kinks and jumps of abs, fmin, fmax, sign and if_else, which a random point lands
// on with probability zero. Numbers come from std::mt19937 without the standard distributions,
// whose output differs between standard libraries, so a seed means the same test everywhere.
#pragma once

#include <cstdint>
#include <random>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

#include "rmpc/codegen/expr.h"

namespace rmpc::testing {

class RandomExpr {
 public:
  RandomExpr(std::uint32_t seed, std::vector<codegen::Expr> variables)
      : gen_(seed), vars_(std::move(variables)) {
    if (vars_.empty()) throw std::invalid_argument("RandomExpr: no variables");
  }

  double uniform(double lo, double hi) {
    return lo + (hi - lo) * (static_cast<double>(gen_()) / 4294967296.0);
  }
  int below(int n) { return static_cast<int>(gen_() % static_cast<std::uint32_t>(n)); }

  std::vector<double> point(std::size_t n, double lo = -1.5, double hi = 1.5) {
    std::vector<double> p(n);
    for (double& v : p) v = uniform(lo, hi);
    return p;
  }

  // A random expression of the variables with at most `depth` levels of constructions. Random
  // numbers are drawn in a sequenced order, so a seed gives the same expression everywhere.
  codegen::Expr operator()(int depth) {
    using namespace codegen;  // NOLINT: the elementary functions, by name
    if (depth <= 0 || below(10) == 0) return leaf();
    const Expr u = (*this)(depth - 1);
    auto v = [&] { return (*this)(depth - 1); };
    switch (below(27)) {
      case 0:
        return u + v();
      case 1:
        return u - v();
      case 2:
        return u * v();
      case 3:
        return u / (1.5 + sin(v()));  // denominator in [0.5, 2.5]
      case 4:
        return -u;
      case 5:
        return sqr(u);
      case 6:
        return sqrt(1.0 + sqr(u));
      case 7:
        return log(1.0 + sqr(u));
      case 8:
        return exp(tanh(u));
      case 9:
        return sin(u);
      case 10:
        return cos(u);
      case 11:
        return tan(tanh(u));  // |tanh u| < 1 < pi/2
      case 12:
        return asin(0.9 * tanh(u));
      case 13:
        return acos(0.9 * tanh(u));
      case 14:
        return atan(u);
      case 15:
        return tanh(u);
      case 16:
        return abs(u);
      case 17: {  // integer exponents: any base for positive ones, positive bases otherwise
        static constexpr int kExponents[] = {3, 4, -1, -2};
        const int k = kExponents[below(4)];
        return k > 0 ? pow(u, k) : pow(1.0 + sqr(u), k);
      }
      case 18:
        return pow(1.0 + sqr(u), uniform(-1.5, 2.5));
      case 19:
        return pow(1.0 + sqr(u), tanh(v()));  // variable exponent
      case 20:
        return atan2(u, 0.5 + sqr(v()));  // right half-plane
      case 21:
        return atan2(1.0 + sqr(u), v());  // upper half-plane: no branch cut
      case 22:
        return fmin(u, v());
      case 23:
        return fmax(u, v());
      case 24:
        return sign(u) * v();
      case 25: {  // sequenced: the order of evaluation of arguments is unspecified
        const Expr c = condition(u, v());
        const Expr a = v();
        return if_else(c, a, v());
      }
      default: {
        const double c = uniform(-2.0, 2.0);
        return u * c + v();
      }
    }
  }

 private:
  codegen::Expr leaf() {
    if (below(4) == 0) return codegen::Expr(uniform(-2.0, 2.0));
    return vars_[static_cast<std::size_t>(below(static_cast<int>(vars_.size())))];
  }

  codegen::Expr condition(const codegen::Expr& a, const codegen::Expr& b) {
    switch (below(9)) {
      case 0:
        return a < b;
      case 1:
        return a <= b;
      case 2:
        return a > b;
      case 3:
        return a >= b;
      case 4:
        return a == b;
      case 5:
        return a != b;
      case 6:
        return !(a < b);
      case 7:
        return (a < b) && (b > 0.0);
      default:
        return (a < b) || (a > 1.0);
    }
  }

  std::mt19937 gen_;
  std::vector<codegen::Expr> vars_;
};

}  // namespace rmpc::testing
