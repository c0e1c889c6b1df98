// The README's "Write your own model", complete: a symbolic model of the arm's reach,
// differentiated and emitted as C into the folder given (default: out).
// Target: rmpc::codegen (find_package(rmpc COMPONENTS codegen), or add_subdirectory of rmpc).
// tests/CMakeLists.txt compiles and runs it; the README shows the part between the markers.
#include <Eigen/Core>
#include <string>

#include "rmpc/codegen/code_generator.h"   // CodeGenerator
#include "rmpc/codegen/differentiation.h"  // gradient, jacobian
#include "rmpc/codegen/expr_num_traits.h"  // Expr in Eigen: symbols, to_std
#include "rmpc/codegen/function.h"         // Function
#include "rmpc/model/arm_kinematics.h"     // end_effector

int main(int argc, char** argv) {
  const std::string out = argc > 1 ? argv[1] : "out";
  // [readme]
  using namespace rmpc::codegen;
  auto x = symbols("x", 4);  // Eigen vector of symbols: alpha, beta, gamma, theta
  Eigen::Matrix<Expr, 3, 1> p4 = rmpc::model::end_effector<Expr>({2.5, 2.0, 1.0}, x);
  Expr f = p4.squaredNorm();
  Function fun(
      "reach", {{"x", to_std(x)}},
      {{"f", f}, {"grad", gradient(f, to_std(x))}, {"jac", jacobian(to_std(p4), to_std(x))}});
  CodeGenOptions options;
  options.prefix = "arm_";  // every C symbol starts with it
  CodeGenerator cg("reach", options);
  cg.add(fun);
  cg.write(out);  // out/reach.c, out/reach.h
  // [/readme]
  return 0;
}
