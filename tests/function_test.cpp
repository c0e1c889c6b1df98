// Function and the Algorithm it interprets: values, argument checking, names, work-slot
// liveness, dead code and the order of writes and reads.
#include "rmpc/codegen/function.h"

#include <bit>
#include <catch2/catch.hpp>
#include <cmath>
#include <functional>
#include <limits>
#include <random>
#include <string>
#include <vector>

#include "chain_rollout.h"
#include "random_expr.h"
#include "rmpc/codegen/algorithm.h"
#include "rmpc/codegen/differentiation.h"
#include "rmpc/codegen/expr_num_traits.h"

namespace {

namespace cg = rmpc::codegen;
using Catch::Matchers::Contains;
using cg::Algorithm;
using cg::Expr;
using cg::ExprMatrix;
using cg::Function;
using cg::Instruction;
using cg::Op;
using cg::Operand;
using Values = std::vector<std::vector<double>>;

std::string invalid_argument_message(const std::function<void()>& f) {
  try {
    f();
  } catch (const std::invalid_argument& e) {
    return e.what();
  }
  return "<no std::invalid_argument thrown>";
}

bool same(double x, double y) {
  return (std::isnan(x) && std::isnan(y)) ||
         std::bit_cast<std::uint64_t>(x) == std::bit_cast<std::uint64_t>(y);
}

bool same(const Values& a, const Values& b) {
  if (a.size() != b.size()) return false;
  for (std::size_t i = 0; i < a.size(); ++i) {
    if (a[i].size() != b[i].size()) return false;
    for (std::size_t k = 0; k < a[i].size(); ++k)
      if (!same(a[i][k], b[i][k])) return false;
  }
  return true;
}

// The inputs and outputs a Function was made from, to build Algorithms from directly.
struct Graph {
  std::vector<std::vector<Expr>> in, out;
};
Graph graph_of(const Function& f) {
  Graph g;
  for (int i = 0; i < f.n_in(); ++i) g.in.push_back(f.input(i).symbols);
  for (int j = 0; j < f.n_out(); ++j) g.out.push_back(f.output(j).value.nonzeros());
  return g;
}

// An interpreter of an Algorithm written independently of Function::eval. It also checks that
// every output element is written exactly once.
Values run(const Algorithm& alg, const Values& args, const Graph& g) {
  Values res;
  std::vector<std::vector<int>> writes;
  for (const auto& o : g.out) {
    res.emplace_back(o.size(), std::nan(""));
    writes.emplace_back(o.size(), 0);
  }
  std::vector<double> w(static_cast<std::size_t>(alg.work_size), std::nan(""));
  auto get = [&](const Operand& o) {
    switch (o.kind) {
      case Operand::Kind::kWork:
        return w.at(static_cast<std::size_t>(o.index));
      case Operand::Kind::kInput:
        return args.at(static_cast<std::size_t>(o.index)).at(static_cast<std::size_t>(o.element));
      case Operand::Kind::kConstant:
        return alg.constants.at(static_cast<std::size_t>(o.index));
    }
    return std::nan("");
  };
  for (const Instruction& ins : alg.instructions) {
    if (ins.kind == Instruction::Kind::kOutput) {
      const auto j = static_cast<std::size_t>(ins.dest), k = static_cast<std::size_t>(ins.element);
      res.at(j).at(k) = get(ins.arg[0]);
      ++writes.at(j).at(k);
    } else {
      const double b = cg::info(ins.op).arity == 2 ? get(ins.arg[1]) : 0.0;
      w.at(static_cast<std::size_t>(ins.dest)) = cg::evaluate(ins.op, get(ins.arg[0]), b);
    }
  }
  int wrong_writes = 0;
  for (const auto& wj : writes)
    for (int n : wj) wrong_writes += n != 1;
  CHECK(wrong_writes == 0);
  return res;
}

// Walks the instructions of `alg` next to those of `ref`, the same graph built with one slot per
// operation, tracking in each work slot which instruction wrote it last (-1: never written, its
// valid flag clear). Every work operand must be valid when read and hold the value that `ref`
// reads there; a slot reused too early, or read before it is written, fails this.
void check_dataflow(const Algorithm& alg, const Algorithm& ref) {
  REQUIRE(ref.work_size == ref.n_operations);
  REQUIRE(alg.n_operations == ref.n_operations);
  REQUIRE(alg.instructions.size() == ref.instructions.size());
  std::vector<int> holder(static_cast<std::size_t>(alg.work_size), -1);
  std::vector<int> ref_holder(static_cast<std::size_t>(ref.work_size), -1);
  int n_compute = 0, unwritten = 0, wrong_value = 0, mismatched = 0;
  auto slot = [](const std::vector<int>& h, int s) {
    return s >= 0 && s < static_cast<int>(h.size()) ? h[static_cast<std::size_t>(s)] : -2;
  };
  for (std::size_t p = 0; p < alg.instructions.size(); ++p) {
    const Instruction &a = alg.instructions[p], &b = ref.instructions[p];
    const bool output = a.kind == Instruction::Kind::kOutput;
    if (a.kind != b.kind || (!output && a.op != b.op) ||
        (output && (a.dest != b.dest || a.element != b.element))) {
      ++mismatched;
      continue;
    }
    for (int k = 0; k < (output ? 1 : cg::info(a.op).arity); ++k) {
      const Operand &oa = a.arg[k], &ob = b.arg[k];
      if (oa.kind == ob.kind && oa.kind == Operand::Kind::kWork) {
        const int wa = slot(holder, oa.index), wb = slot(ref_holder, ob.index);
        if (wa < 0 || wb < 0)
          ++unwritten;
        else if (wa != wb)
          ++wrong_value;
      } else if (oa.kind != ob.kind || oa.index != ob.index || oa.element != ob.element) {
        ++mismatched;
      }
    }
    if (!output) {
      ++n_compute;
      REQUIRE(slot(holder, a.dest) != -2);
      REQUIRE(slot(ref_holder, b.dest) == -1);  // the reference never reuses a slot
      holder[static_cast<std::size_t>(a.dest)] = static_cast<int>(p);
      ref_holder[static_cast<std::size_t>(b.dest)] = static_cast<int>(p);
    }
  }
  CHECK(n_compute == alg.n_operations);
  CHECK(mismatched == 0);
  CHECK(unwritten == 0);
  CHECK(wrong_value == 0);
}

// Builds f's graph with and without slot reuse and checks both against each other, structurally
// and numerically, and against Function's own interpreter, at a few random points.
void check_liveness(const Function& f, std::uint32_t seed) {
  const Graph g = graph_of(f);
  const Algorithm ref = Algorithm::build(g.in, g.out, false);
  const Algorithm alg = Algorithm::build(g.in, g.out, true);
  CHECK(alg.work_size <= ref.work_size);
  CHECK(alg.work_size == f.work_size());
  check_dataflow(alg, ref);
  std::mt19937 gen(seed);
  for (int trial = 0; trial < 3; ++trial) {
    Values args;
    for (const auto& in : g.in) {
      args.emplace_back();
      for (std::size_t k = 0; k < in.size(); ++k)
        args.back().push_back(static_cast<double>(gen()) / 2147483648.0 - 1);
    }
    const Values want = run(ref, args, g);
    CHECK(same(run(alg, args, g), want));
    CHECK(same(f(args), want));
  }
}

}  // namespace

TEST_CASE("the interpreter computes the outputs") {
  const Expr x = Expr::symbol("x"), y = Expr::symbol("y");
  const ExprMatrix diag(cg::Sparsity::from_triplets(2, 2, {{0, 0}, {1, 1}}), {sin(x), y * y});
  // Outputs may be computed, or be an input or a constant directly.
  const Function f(
      "f", {{"x", {x}}, {"y", {y}}},
      {{"s", x * y + sin(x)}, {"q", std::vector<Expr>{x / y, y - x, 2.0, x}}, {"D", diag}});
  CHECK(f.n_in() == 2);
  CHECK(f.n_out() == 3);
  CHECK(f.nnz_out(1) == 4);
  CHECK(f.sparsity_out(2) == diag.sparsity());
  const auto r = f({{0.5}, {2.0}});
  REQUIRE(r.size() == 3);
  CHECK(r[0] == std::vector<double>{0.5 * 2.0 + std::sin(0.5)});
  CHECK(r[1] == std::vector<double>{0.25, 1.5, 2.0, 0.5});
  CHECK(r[2] == std::vector<double>{std::sin(0.5), 4.0});
  CHECK(f.index_in("y") == 1);
  CHECK(f.index_out("q") == 1);
  CHECK(f.index_out("D") == 2);
  CHECK_THROWS_AS(f.index_in("q"), std::out_of_range);
  CHECK_THROWS_WITH(f.index_out("nope"), Contains("'nope'"));
}

TEST_CASE("the interpreter evaluates every operation as the constant folder does") {
  const Expr a = Expr::symbol("a"), b = Expr::symbol("b");
  const std::vector<double> values = {-2.5, -1.0, -0.0, 0.0,
                                      0.25, 1.0,  3.0,  std::numeric_limits<double>::infinity()};
  for (const auto& oi : cg::kOpTable) {
    if (oi.arity == 0) continue;
    const Function f("f", {{"a", {a}}, {"b", {b}}}, {{"r", Expr::make(oi.op, a, b)}});
    CHECK(f.n_operations() == 1);
    for (double va : values)
      for (double vb : values) {
        INFO(oi.name << "(" << va << ", " << vb << ")");
        CHECK(same(f({{va}, {vb}})[0][0], Expr::make(oi.op, va, vb).value()));
      }
  }
}

TEST_CASE("misuse of a Function is reported with std::invalid_argument") {
  const Expr x = Expr::symbol("x"), y = Expr::symbol("y"), q = Expr::symbol("q");
  const Function f("f", {{"x", {x}}, {"u", {y, q}}}, {{"out", x * y + q}});
  SECTION("when calling it") {
    CHECK_THAT(invalid_argument_message([&] { f({{1.0}}); }),
               Contains("'f'") && Contains("takes 2 inputs, got 1"));
    CHECK_THAT(invalid_argument_message([&] {
                 f({{1.0}, {2.0}});
               }),
               Contains("'u'") && Contains("has 2 elements, got 1"));
    CHECK_THAT(invalid_argument_message([&] { f({{1.0, 2.0}, {2.0, 3.0}}); }), Contains("'x'"));
  }
  SECTION("when making it") {
    CHECK_THAT(invalid_argument_message([&] {
                 Function("g", {{"x", {x + 1}}}, {{"o", x}});
               }),
               Contains("'g'") && Contains("(x+1)") && Contains("not a symbol"));
    CHECK_THAT(invalid_argument_message([&] {
                 Function("g", {{"a", {x, y}}, {"b", {x}}}, {{"o", x}});
               }),
               Contains("'x'") && Contains("twice"));
    CHECK_THAT(invalid_argument_message([&] {
                 Function("g", {{"a", {x}}, {"a", {y}}}, {{"o", x}});
               }),
               Contains("input name 'a'"));
    CHECK_THAT(invalid_argument_message([&] {
                 Function("g", {{"a", {x}}}, {{"o", x}, {"o", 2 * x}});
               }),
               Contains("output name 'o'"));
    // The free symbol and the first output that needs it are named.
    CHECK_THAT(invalid_argument_message([&] {
                 Function("g", {{"x", {x}}}, {{"first", x}, {"second", sin(x * q)}});
               }),
               Contains("'q'") && Contains("'second'") && Contains("not an input"));
  }
}

TEST_CASE("eval skips outputs whose result pointer is null") {
  const Expr x = Expr::symbol("x");
  const Function f("f", {{"x", {x}}}, {{"a", sin(x)}, {"b", std::vector<Expr>{cos(x), x * x}}});
  const double in = 0.3;
  const double* arg[] = {&in};
  double b[2] = {std::nan(""), std::nan("")};
  double* res[] = {nullptr, b};
  std::vector<double> w(static_cast<std::size_t>(f.work_size()));
  f.eval(arg, res, w.data());
  CHECK(b[0] == std::cos(0.3));
  CHECK(b[1] == 0.3 * 0.3);
  double a = 0;
  res[0] = &a;
  res[1] = nullptr;
  f.eval(arg, res, w.data());
  CHECK(a == std::sin(0.3));
}

TEST_CASE("slot reuse changes nothing but the size of the work array") {
  SECTION("random expressions and their derivatives") {
    const auto x = cg::to_std(cg::symbols("x", 4));
    for (std::uint32_t seed = 0; seed < 60; ++seed) {
      INFO("seed " << seed);
      rmpc::testing::RandomExpr gen(seed, x);
      std::vector<Expr> f;
      f.reserve(3);
      for (int i = 0; i < 3; ++i) f.push_back(gen(6));
      const Function fn("f", {{"x", x}},
                        {{"f", f}, {"J", cg::jacobian(f, x)}, {"g", cg::gradient(f[0], x)}});
      check_liveness(fn, seed);
    }
  }
  SECTION("single-shooting rollout") {
    check_liveness(rmpc::testing::single_shooting_rollout(20), 1);
  }
  SECTION("multiple-shooting rollout with its derivatives") {
    const auto ms = rmpc::testing::multiple_shooting_rollout(8);
    const auto lambda = cg::to_std(cg::symbols("lambda", static_cast<int>(ms.g.size())));
    const Expr sigma = Expr::symbol("sigma");
    const Function fn("nlp", {{"w", ms.w}, {"p", ms.p}, {"sigma", {sigma}}, {"lambda", lambda}},
                      {{"f", ms.f},
                       {"g", ms.g},
                       {"grad_f", cg::gradient(ms.f, ms.w)},
                       {"jac_g", cg::jacobian(ms.g, ms.w)},
                       {"hess", cg::lagrangian_hessian(ms.f, ms.g, ms.w, sigma, lambda)}});
    check_liveness(fn, 2);
  }
}

TEST_CASE("the work array of a rollout stays small as the horizon grows") {
  for (int n : {10, 40, 160}) {
    const Function f = rmpc::testing::single_shooting_rollout(n);
    WARN("single shooting N = " << n << ": work " << f.work_size() << ", operations "
                                << f.n_operations() << ", instructions "
                                << f.algorithm().instructions.size());
    CHECK(4 * f.work_size() < f.n_operations());
  }
}

TEST_CASE("a Function computes only what its outputs need") {
  const Expr x = Expr::symbol("x"), y = Expr::symbol("y"), z = Expr::symbol("z");
  const Expr a = sin(x) + cos(y);
  const Expr big = a * exp(z) + sqrt(z);
  const std::vector<Function::Input> in{{"x", {x}}, {"y", {y}}, {"z", {z}}};
  const Function part("part", in, {{"a", a}});
  CHECK(part.n_operations() == 3);
  for (const Instruction& ins : part.algorithm().instructions)
    if (ins.kind == Instruction::Kind::kCompute) {
      CHECK(ins.op != Op::kExp);
      CHECK(ins.op != Op::kSqrt);
    }
  CHECK(Function("whole", in, {{"big", big}}).n_operations() == 7);
  // Shared subexpressions are computed once, however many outputs use them.
  CHECK(Function("twice", in, {{"a", a}, {"b", std::vector<Expr>{a, a * a}}}).n_operations() == 4);

  // Of a 10-step rollout, only the first step is computed when only its position is asked for.
  const Function roll = rmpc::testing::single_shooting_rollout(10);
  const auto& p = roll.output(0).value.nonzeros();
  const Function first("first", {{"x0", roll.input(0).symbols}, {"u", roll.input(1).symbols}},
                       {{"p1", std::vector<Expr>{p[0], p[1], p[2]}}});
  CHECK(first.n_operations() == rmpc::testing::single_shooting_rollout(1).n_operations());
}
