// A stage written once and used twice: substitute() and Function::call, which instantiate a
// stage's Function symbolically, and CodeGenerator::add_loop, which emits the loop that calls it,
// with the checks of its declared description (StageLoop).
#include <catch2/catch.hpp>
#include <cmath>
#include <string>
#include <vector>

#include "rmpc/codegen/code_generator.h"
#include "rmpc/codegen/expr_num_traits.h"
#include "rmpc/codegen/function.h"
#include "rmpc/codegen/substitute.h"

namespace {

namespace cg = rmpc::codegen;
using Catch::Matchers::Contains;
using cg::Expr;
using cg::Function;
using cg::StageLoop;

// f(k, x) = (1 + k) x^2 + sin(x): a stage of one variable and its number.
Function square_stage() {
  const Expr k = Expr::symbol("k"), x = Expr::symbol("x");
  return Function("stage", {{"k", {k}}, {"x", {x}}}, {{"f", (1.0 + k) * x * x + sin(x)}});
}

// The sum over 3 stages of square_stage on v[0], v[1], v[2].
StageLoop sum_loop() {
  StageLoop loop{"stage", 3, {}, {{0}, {0}, {0}}};
  const StageLoop::Source k{StageLoop::kStageIndex, 0, 0}, x{0, 0, 1};
  loop.gather = {{k, k}, {x, x}};
  return loop;
}

Function sum_signature() {
  const auto v = cg::to_std(cg::symbols("v", 3));
  return Function("sum", {{"v", v}}, {{"sum", Expr(0.0)}});
}

}  // namespace

TEST_CASE("substitute rebuilds the graph on the replacements, folding constants") {
  const Expr x = Expr::symbol("x"), y = Expr::symbol("y"), z = Expr::symbol("z");
  const Expr e = (1.0 + 0.5 * x) * y + cos(x);
  const Expr direct = (1.0 + 0.5 * 2.0) * z + cos(Expr(2.0));
  const auto out = cg::substitute({e, x}, {x, y}, {Expr(2.0), z});
  REQUIRE(out.size() == 2);
  CHECK(out[0].is(direct));  // the very node building it on z would give
  CHECK(out[1].is_constant(2.0));
  CHECK(cg::substitute({e}, {}, {})[0].is(e));
  CHECK_THROWS_WITH(cg::substitute({e}, {x}, {}), Contains("1 symbols but 0 replacements"));
  CHECK_THROWS_WITH(cg::substitute({e}, {x + y}, {z}), Contains("element 0"));
}

TEST_CASE("Function::call instantiates the outputs on the arguments") {
  const Function f = square_stage();
  const Expr u = Expr::symbol("u");
  const auto out = f.call({{Expr(2.0)}, {u}});
  REQUIRE(out.size() == 1);
  REQUIRE(out[0].size() == 1);
  CHECK(out[0][0].is(3.0 * u * u + sin(u)));
  CHECK_THROWS_WITH(f.call({{Expr(2.0)}}), Contains("called with 1 inputs, takes 2"));
  CHECK_THROWS_WITH(f.call({{Expr(2.0)}, {u, u}}), Contains("input 'x' has 1 elements"));
}

TEST_CASE("add_loop emits the stage loop from its tables, after the stage function") {
  cg::CodeGenerator gen("pkg", {"p_", cg::CodeGenOptions::Real::kDouble, {}});
  gen.add(square_stage());
  gen.add_loop(sum_signature(), sum_loop());
  const std::string c = gen.source();
  // The gather table: runs of k (arg -1) at every stage, then of v[k].
  CHECK_THAT(c,
             Contains("static const int p_sum_gather[] = {1, -1, 0, -1, 0, 0, 1, 0, 0, 0, 0, 1};"));
  CHECK_THAT(c, Contains("static const int p_sum_starts[] = {0, 1};"));
  CHECK_THAT(c, Contains("static const int p_sum_scatter_0[] = {0, 0};"));
  CHECK_THAT(c, Contains("for (k = 0; k < 3; ++k) {"));
  CHECK_THAT(c, Contains("if (p_stage(sarg, sres, sw)) return 1;"));
  // Work: the 2 gathered inputs, the stage's 1 output and its work array.
  CHECK_THAT(gen.header(), Contains("#define P_SUM_SZ_W 4"));
  CHECK(gen.functions().back().name() == "sum");
}

TEST_CASE("add_loop rejects a description that does not fit the stage or the signature") {
  cg::CodeGenerator gen("pkg", {});
  CHECK_THROWS_WITH(gen.add_loop(sum_signature(), sum_loop()),
                    Contains("calls 'stage', which is not in the package"));
  gen.add(square_stage());
  auto fails = [&](const StageLoop& loop, const std::string& why) {
    CHECK_THROWS_WITH(gen.add_loop(sum_signature(), loop), Contains(why));
  };
  StageLoop loop = sum_loop();
  loop.gather.pop_back();
  fails(loop, "1 gathered elements for 2 stage inputs");
  loop = sum_loop();
  loop.gather[1].rest.stride = 2;  // v[4] at k = 2
  fails(loop, "stage input element 1 is gathered from outside the inputs");
  loop = sum_loop();
  loop.gather[1].first.arg = 1;  // sum has one input
  fails(loop, "stage input element 1 is gathered from outside the inputs");
  loop = sum_loop();
  loop.scatter.pop_back();
  fails(loop, "2 scatter rows for 3 stages");
  loop = sum_loop();
  loop.scatter[1] = {1};
  fails(loop, "a scatter entry is outside the output");
  loop = sum_loop();
  loop.stages = 5;
  loop.scatter = {{0}, {0}, {0}, {-1}, {0}};  // stage 3 drops what stages 1, 2 and 4 add
  loop.gather[1].rest.stride = 0;
  fails(loop, "the nonzeros of stage 3 do not repeat");
  CHECK(gen.functions().size() == 1);  // nothing half-added
}
