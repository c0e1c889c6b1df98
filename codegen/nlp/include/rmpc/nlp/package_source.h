// The C solver package of an Nlp: what Ipopt (through rmpc::solver) or firmware needs, as one
// .c and one .h. Functions, each with the calling convention of codegen::CodeGenerator:
//   f(w, p) -> f               objective
//   grad_f(w, p) -> grad_f     its gradient
//   g(w, p) -> g               constraints
//   jac_g(w, p) -> jac_g       their sparse Jacobian (n_g x n_w)
//   hess_l(w, p, sigma, lambda) -> hess_l
//                              lower triangle of the Hessian of sigma f + lambda' g
//   w0(p) -> w0                the initial guess
// Data: the macros N_W, N_G, N_P, HORIZON, STAGE_W, STAGE_G and the same in the array dims
// (with the numbers of blocks of w, g and p last); the arrays lbw, ubw, lbg, ubg (INFINITY where
// unbounded); the layouts of w, g and p (Nlp::w_layout ...), each block as a macro with its
// meaning and unit, W_<NAME>(k) where stage k's starts (P_<NAME> for a block held once) and
// W_<NAME>_SIZE, and as the tables w_block_names and w_blocks (offset, stride, size), the same
// for g and p.
#pragma once

#include <string>

#include "rmpc/codegen/code_generator.h"
#include "rmpc/nlp/nlp.h"

namespace rmpc::nlp {

// Names of the package's functions, in the order they are emitted.
inline constexpr const char* kPackageFunctions[] = {"f", "grad_f", "g", "jac_g", "hess_l", "w0"};

// The default file name and C prefix (without its trailing '_') of an arm's package: the arm's
// name made an identifier, and the horizon, e.g. default_arm_n20.
std::string package_name(const std::string& arm_name, int horizon);

codegen::CodeGenerator solver_package(const Nlp& nlp, const std::string& basename,
                                      const codegen::CodeGenOptions& options);

// The horizon-loop form of the same package: the same functions, inputs, outputs, sparsity and
// data, but f, grad_f, g, jac_g and hess_l are loops over the horizon (CodeGenerator::add_loop)
// that call the derivatives of nlp.stage (loop_stage_f, _grad_f, _g, _jac_g, _hess_l, of k, x,
// w, q, and sigma and lambda of the stage) and scatter their nonzeros with tables whose size does
// not depend on the horizon; w0 stays straight-line. Throws std::invalid_argument when nlp has no
// stage or the stages' nonzeros do not repeat.
codegen::CodeGenerator solver_package_loop(const Nlp& nlp, const std::string& basename,
                                           const codegen::CodeGenOptions& options);

}  // namespace rmpc::nlp
