// Nlp: a parametric nonlinear program  min f(w, p)  s.t.  lbg <= g(w, p) <= ubg, lbw <= w <= ubw,
// held symbolically, with its initial guess as a function of the parameters and the layout of
// its parameter vector. What the package generator turns into C and Ipopt solves.
#pragma once

#include <functional>
#include <limits>
#include <optional>
#include <string>
#include <vector>

#include "rmpc/codegen/expr.h"
#include "rmpc/codegen/function.h"

namespace rmpc::nlp {

inline constexpr double kInf = std::numeric_limits<double>::infinity();

// A named block of w, g or p. Per stage (stride > 0), its element i of stage k = 0 .. N-1 is at
// offset + stride k + i; held once (stride 0), at offset + i. The generated header names it, with
// its meaning and unit, so that code using a package reads u_0 or sets z_req_k by name.
struct Block {
  std::string name;  // a C identifier, unique within its vector
  int offset = 0;
  int stride = 0;
  int size = 0;
  std::string meaning;  // one line
  std::string unit;     // e.g. "rad/s", "m", "1"
};

// The stage of a stage-structured Nlp, written once: stage k = 0 .. N-1 has the variables
// w[k stage_w .. (k+1) stage_w) and the constraints g[k stage_g .. (k+1) stage_g), and adds f to
// the objective. equations is the Function (k, x, w, q) -> (f, g) of one stage: k the stage
// number, x the state entering it, p[x0_in_p ..] at k = 0 and w[(k-1) stage_w + x_in_w ..] after,
// w its variables, q its parameters, q[i] = p[q_offset[i] + q_stride[i] k]. The straight-line
// problem instantiates it N times (instantiate_stages), the horizon-loop package calls it in a C
// loop.
struct Stage {
  codegen::Function equations;
  int x_in_w = 0;
  int x0_in_p = 0;
  std::vector<int> q_offset, q_stride;
  std::vector<double> lbw, ubw, lbg, ubg;  // of one stage, the same at every k
  std::vector<codegen::Expr> w0;           // one stage's initial guess, a function of the Nlp's p
};

struct Nlp {
  std::string name;
  std::vector<codegen::Expr> w;  // decision variables (symbols)
  std::vector<codegen::Expr> p;  // parameters (symbols)
  codegen::Expr f;
  std::vector<codegen::Expr> g;
  std::vector<double> lbw, ubw, lbg, ubg;  // +-infinity where unbounded
  std::vector<codegen::Expr> w0;           // initial guess, a function of p
  // Every element of w, g and p in exactly one block of its layout.
  std::vector<Block> w_layout, g_layout, p_layout;
  int horizon = 0;             // stages; w and g are stage by stage
  int stage_w = 0;             // variables per stage
  int stage_g = 0;             // constraints per stage
  std::optional<Stage> stage;  // the stage w, g and f are made of (instantiate_stages)

  int n_w() const { return static_cast<int>(w.size()); }
  int n_g() const { return static_cast<int>(g.size()); }
  int n_p() const { return static_cast<int>(p.size()); }
  // Throws std::logic_error if sizes disagree or a layout does not cover its vector once.
  void check() const;
};

// Appends stage k = 0 .. horizon-1 of nlp.stage to w, g, f, their bounds and w0: the stage's
// equations called on stage k's state, variables(k) and parameters. Throws std::logic_error
// when the stage does not fit the problem's sizes and p.
void instantiate_stages(Nlp& nlp,
                        const std::function<std::vector<codegen::Expr>(int k)>& variables);

}  // namespace rmpc::nlp
