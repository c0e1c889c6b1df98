// The expression graph: hash-consing, constant folding, the construction-time identities, node
// lifetime, deep graphs and Eigen interoperability.
#include "rmpc/codegen/expr.h"

#include <Eigen/Core>
#include <bit>
#include <catch2/catch.hpp>
#include <cmath>
#include <cstdlib>
#include <limits>
#include <vector>

#include "limit_malloc.h"
#include "rmpc/codegen/expr_num_traits.h"
#include "rmpc/codegen/function.h"
#include "rmpc/model/arm_kinematics.h"

namespace {

using rmpc::codegen::Expr;
using rmpc::codegen::Function;
using rmpc::codegen::info;
using rmpc::codegen::kOpTable;
using rmpc::codegen::Op;

// Dies after main() returns, after every thread_local: node destruction must not rely on
// objects that are gone by then (AddressSanitizer reports it if it does).
const Expr kStaticExpr = sin(Expr::symbol("s")) * 2.0 + 1.0;

// The operations written independently of op.cpp, with std:: math. No default: a new Op makes
// this switch incomplete, which -Wswitch -Werror turns into a build failure.
double reference(Op op, double a, double b) {
  switch (op) {
    case Op::kAdd:
      return a + b;
    case Op::kSub:
      return a - b;
    case Op::kMul:
      return a * b;
    case Op::kDiv:
      return a / b;
    case Op::kPow:
      return std::pow(a, b);
    case Op::kAtan2:
      return std::atan2(a, b);
    case Op::kFmin:
      return std::fmin(a, b);
    case Op::kFmax:
      return std::fmax(a, b);
    case Op::kLt:
      return a < b;
    case Op::kLe:
      return a <= b;
    case Op::kEq:
      return a == b;
    case Op::kNe:
      return a != b;
    case Op::kAnd:
      return a != 0 && b != 0;
    case Op::kOr:
      return a != 0 || b != 0;
    case Op::kIfElseZero:
      return a != 0 ? b : 0.0;
    case Op::kNeg:
      return -a;
    case Op::kSqr:
      return a * a;
    case Op::kSqrt:
      return std::sqrt(a);
    case Op::kSin:
      return std::sin(a);
    case Op::kCos:
      return std::cos(a);
    case Op::kTan:
      return std::tan(a);
    case Op::kAsin:
      return std::asin(a);
    case Op::kAcos:
      return std::acos(a);
    case Op::kAtan:
      return std::atan(a);
    case Op::kExp:
      return std::exp(a);
    case Op::kLog:
      return std::log(a);
    case Op::kTanh:
      return std::tanh(a);
    case Op::kAbs:
      return std::fabs(a);
    case Op::kSign:
      return a > 0 ? 1.0 : a < 0 ? -1.0 : 0.0;
    case Op::kNot:
      return a == 0;
    case Op::kConstant:
    case Op::kSymbol:
    case Op::kCount:
      break;
  }
  FAIL("no reference for " << info(op).name);
  return 0;
}

// Bitwise identical, or both NaN.
bool same(double x, double y) {
  return (std::isnan(x) && std::isnan(y)) ||
         std::bit_cast<std::uint64_t>(x) == std::bit_cast<std::uint64_t>(y);
}

// Operands covering signs, signed zeros, the domain edges of asin/acos/log/sqrt and beyond.
const std::vector<double> kValues = {
    -2.5, -1.0, -0.5, -0.0, 0.0, 0.25, 1.0, 2.0, 3.0, std::numeric_limits<double>::infinity()};

}  // namespace

TEST_CASE("structurally identical expressions are one node") {
  const Expr x = Expr::symbol("x"), y = Expr::symbol("y"), z = Expr::symbol("z");
  CHECK((sin(x) * y + z).is(sin(x) * y + z));
  CHECK(Expr(1.5).is(Expr(1.5)));
  CHECK(Expr(std::nan("")).is(Expr(std::nan(""))));
  // The two zeros differ (1/x tells them apart), though both count as zero.
  CHECK_FALSE(Expr(0.0).is(Expr(-0.0)));
  CHECK(Expr(-0.0).is_zero());
  CHECK(Expr().is(Expr(0.0)));

  SECTION("commutative operations in either order") {
    CHECK((x * y).is(y * x));
    CHECK((x + y).is(y + x));
    CHECK(fmin(x, y).is(fmin(y, x)));
    CHECK(fmax(x, y).is(fmax(y, x)));
    CHECK((x == y).is(y == x));
    CHECK((x != y).is(y != x));
    CHECK((x && y).is(y && x));
    CHECK((x || y).is(y || x));
    CHECK((sin(x) * y + z).is(z + y * sin(x)));
    CHECK((x > y).is(y < x));
    CHECK((x >= y).is(y <= x));
  }
  SECTION("non-commutative operations keep their order") {
    CHECK_FALSE((x - y).is(y - x));
    CHECK_FALSE((x / y).is(y / x));
    CHECK_FALSE(pow(x, y).is(pow(y, x)));
    CHECK_FALSE(atan2(x, y).is(atan2(y, x)));
    CHECK_FALSE((x < y).is(y < x));
    CHECK_FALSE(if_else_zero(x, y).is(if_else_zero(y, x)));
    CHECK((x - y).dep(0).is(x));
  }
  SECTION("symbols are distinct even with the same name") {
    const Expr x2 = Expr::symbol("x");
    CHECK_FALSE(x.is(x2));
    CHECK(x.name() == x2.name());
    CHECK_FALSE((x + 1).is(x2 + 1));
    CHECK_FALSE((x - x2).is_zero());
    // The structural hash sees names and shapes only, not creation order or identity.
    CHECK((sin(x) * 2.0).hash() == (sin(x2) * 2.0).hash());
  }
}

TEST_CASE("constant folding agrees with std:: math for every operation") {
  int checked = 0;
  for (const auto& oi : kOpTable) {
    if (oi.arity == 0) {
      CHECK_THROWS_AS(Expr::make(oi.op, 1.0), std::logic_error);
      continue;
    }
    for (double a : kValues) {
      for (double b : oi.arity == 2 ? kValues : std::vector<double>{0.0}) {
        INFO(oi.name << "(" << a << ", " << b << ")");
        const double want = reference(oi.op, a, b);
        CHECK(same(rmpc::codegen::evaluate(oi.op, a, b), want));
        const Expr folded = Expr::make(oi.op, a, b);
        REQUIRE(folded.is_constant());
        CHECK(same(folded.value(), want));
        ++checked;
      }
    }
  }
  CHECK(checked > 500);
}

TEST_CASE("the safe identities are applied as nodes are made") {
  const Expr x = Expr::symbol("x"), a = Expr::symbol("a"), b = Expr::symbol("b");
  CHECK((x + 0).is(x));
  CHECK((0 + x).is(x));
  CHECK((x - 0).is(x));
  CHECK((0 - x).is(-x));
  CHECK((x * 1).is(x));
  CHECK((1 * x).is(x));
  CHECK((x * 0).is_zero());
  CHECK((0 * x).is_zero());
  CHECK((x - x).is_zero());
  CHECK((-(-x)).is(x));
  CHECK((x / 1).is(x));
  CHECK(pow(x, 0).is_one());
  CHECK(pow(x, 0.0).is_one());
  CHECK(pow(x, 1).is(x));
  CHECK(pow(x, 2).is(sqr(x)));
  CHECK(pow(x, 2.0).is(sqr(x)));
  CHECK(if_else_zero(1.0, x).is(x));
  CHECK(if_else_zero(0.0, x).is_zero());
  CHECK(if_else_zero(a < b, 0.0).is_zero());
  CHECK(if_else(a < b, x, x).is(x));
  CHECK((sin(x) - sin(x)).is_zero());  // by hash-consing, the operands are one node

  SECTION("negations move outwards") {
    CHECK((a + -b).is(a - b));
    CHECK((-a + b).is(b - a));
    CHECK((a - -b).is(a + b));
    CHECK((x * -1).is(-x));
    CHECK((-1 * x).is(-x));
    CHECK((x / -1).is(-x));
    CHECK((-a * b).is(-(a * b)));
    CHECK((a * -b).is(-(a * b)));
    CHECK((-a * -b).is(a * b));
    CHECK((-a / b).is(-(a / b)));
    CHECK((a / -b).is(-(a / b)));
    CHECK((-a / -b).is(a / b));
  }
}

TEST_CASE("identities that are not safe are not applied") {
  const Expr x = Expr::symbol("x");
  // x/x is NaN at 0 and at infinity, 0/x is NaN at 0: both must stay divisions.
  const Expr q = x / x;
  REQUIRE(q.op() == Op::kDiv);
  CHECK((q.dep(0).is(x) && q.dep(1).is(x)));
  const Expr z = 0.0 / x;
  REQUIRE(z.op() == Op::kDiv);
  CHECK(z.dep(0).is_zero());
  // x*x stays the product it was written as.
  const Expr m = x * x;
  REQUIRE(m.op() == Op::kMul);
  CHECK((m.dep(0).is(x) && m.dep(1).is(x)));
  // sqrt(x^2) is |x|, not x; pow(x, 0.5) is not sqrt(x) at -0 and -inf.
  CHECK(sqrt(sqr(x)).op() == Op::kSqrt);
  CHECK(pow(x, 0.5).op() == Op::kPow);
  CHECK((x + x).op() == Op::kAdd);
  // Evaluated, they keep IEEE semantics.
  const Function f("f", {{"x", {x}}}, {{"q", q}, {"z", z}});
  const auto r = f({{0.0}});
  CHECK(std::isnan(r[0][0]));
  CHECK(std::isnan(r[1][0]));
}

TEST_CASE("nodes die with their last reference and the table does not grow") {
  const Expr x = Expr::symbol("x"), y = Expr::symbol("y");
  std::uint64_t first_id;
  {
    const Expr e = sin(x) * y;
    first_id = e.id();
    CHECK((sin(x) * y).id() == first_id);  // alive: found again
  }
  const Expr again = sin(x) * y;  // the old node died, so this one is new
  CHECK(again.id() != first_id);
  CHECK(again.is(y * sin(x)));

  // Building and dropping the same big expression leaves the heap as it was: no stale table
  // entries, no leaked nodes. Nothing is asserted inside the loop (Catch allocates).
  constexpr int kRounds = 4;
  long live[kRounds];
  for (int round = 0; round < kRounds; ++round) {
    {
      Expr e = x;
      for (int i = 0; i < 10000; ++i) e = sin(e) * y + static_cast<double>(i);
      const Expr e2 = e;
      (void)e2;
    }
    live[round] = rmpc::testing::live_heap_blocks();
  }
  // The first round may size the table's bucket array for good; after that, nothing changes.
  for (int round = 2; round < kRounds; ++round) CHECK(live[round] == live[1]);
  CHECK((sin(x) * y + 1.0).is(y * sin(x) + 1.0));
  CHECK(kStaticExpr.op() == Op::kAdd);
}

TEST_CASE("a chain of a million additions is built, counted and destroyed iteratively") {
  const Expr x = Expr::symbol("x");
  {
    Expr e = x;
    for (int i = 0; i < 1000000; ++i) e = e + x;
    CHECK(e.n_nodes() == 1000001);  // x and one addition per step
  }  // destroyed here: a recursive destructor would overflow the stack
  CHECK((x + x).n_nodes() == 2);
}

TEST_CASE("Eigen matrices of expressions") {
  using M3 = Eigen::Matrix<Expr, 3, 3>;
  using V3 = Eigen::Matrix<Expr, 3, 1>;
  M3 A, B;
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j) {
      A(i, j) = Expr::symbol("a" + std::to_string(i) + std::to_string(j));
      B(i, j) = Expr::symbol("b" + std::to_string(i) + std::to_string(j));
    }
  const V3 v = rmpc::codegen::symbols("v", 3);
  const M3 C = A * B;
  const Expr n2 = v.squaredNorm();
  // Products with the identity collapse to the operands themselves.
  const V3 Iv = M3::Identity() * v;
  for (int i = 0; i < 3; ++i) CHECK(Iv[i].is(v[i]));

  const Function f("f",
                   {{"A", rmpc::codegen::to_std(A)},
                    {"B", rmpc::codegen::to_std(B)},
                    {"v", rmpc::codegen::to_std(v)}},
                   {{"C", rmpc::codegen::to_std(C)}, {"n2", n2}});
  Eigen::Matrix3d a, b;
  a << 0.3, -1.2, 2.0, 0.7, 0.1, -0.4, 1.5, 2.5, -3.0;
  b << -0.6, 0.8, 1.1, 2.2, -0.3, 0.9, 0.4, 1.7, -2.1;
  const Eigen::Vector3d vv(0.5, -1.5, 2.25);
  const auto r =
      f({{a.data(), a.data() + 9}, {b.data(), b.data() + 9}, {vv.data(), vv.data() + 3}});
  const Eigen::Matrix3d c = a * b;
  for (int k = 0; k < 9; ++k) CHECK(r[0][k] == Approx(c.data()[k]).epsilon(1e-14));
  CHECK(r[1][0] == Approx(vv.squaredNorm()).epsilon(1e-14));
}

TEST_CASE("the arm model gives the same points with Expr as with double") {
  namespace model = rmpc::model;
  const model::LinkLengths L;
  const auto q = rmpc::codegen::symbols("q", 4);
  const model::ArmPoints<Expr> p = model::arm_points<Expr>(L, q);
  std::vector<Expr> out;
  for (const auto* pk : {&p.p2, &p.p3, &p.p4})
    for (int i = 0; i < 3; ++i) out.push_back((*pk)[i]);
  const Function f("arm", {{"q", rmpc::codegen::to_std(q)}}, {{"points", out}});

  const double joints[][4] = {
      {0.0, 0.0, 0.0, 0.0}, {0.3, -0.7, 1.2, 2.0}, {-1.4, 2.9, -0.2, -3.1}, {3.0, 1.0, -2.5, 0.4}};
  for (const auto& j : joints) {
    const model::Joints<double> x(j[0], j[1], j[2], j[3]);
    const auto want = model::arm_points<double>(L, x);
    const auto got = f({{j, j + 4}})[0];
    int k = 0;
    for (const auto* pk : {&want.p2, &want.p3, &want.p4})
      for (int i = 0; i < 3; ++i, ++k) CHECK(std::abs(got[k] - (*pk)[i]) <= 1e-14);
  }
}
