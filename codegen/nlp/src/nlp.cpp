#include "rmpc/nlp/nlp.h"

#include <set>
#include <stdexcept>

namespace rmpc::nlp {
namespace {

// Every element of a vector of n in exactly one block; each block named once, with its unit.
void check_layout(const Nlp& nlp, const std::string& vector, const std::vector<Block>& layout,
                  int n) {
  auto fail = [&](const std::string& why) {
    throw std::logic_error("Nlp '" + nlp.name + "': " + vector + " layout: " + why);
  };
  std::vector<int> covered(static_cast<std::size_t>(n), 0);
  std::set<std::string> names;
  for (const Block& b : layout) {
    if (!names.insert(b.name).second) fail("block '" + b.name + "' twice");
    if (b.size < 1 || b.stride < 0 || b.meaning.empty() || b.unit.empty())
      fail("block '" + b.name + "' needs a size, a stride >= 0, a meaning and a unit");
    const int stages = b.stride > 0 ? nlp.horizon : 1;
    for (int k = 0; k < stages; ++k)
      for (int i = 0; i < b.size; ++i) {
        const int at = b.offset + b.stride * k + i;
        if (at < 0 || at >= n) fail("block '" + b.name + "' reaches outside");
        if (covered[static_cast<std::size_t>(at)]++)
          fail("block '" + b.name + "' overlaps another");
      }
  }
  for (int i = 0; i < n; ++i)
    if (!covered[static_cast<std::size_t>(i)])
      fail("element " + std::to_string(i) + " is in no block");
}

// The stage's Function is (k, x, w, q) -> (f, g) with the sizes of the problem's stages, and its
// state and parameters are inside w and p.
void check_stage(const Nlp& nlp) {
  const Stage& st = *nlp.stage;
  auto fail = [&](const std::string& why) {
    throw std::logic_error("Nlp '" + nlp.name + "': stage: " + why);
  };
  const codegen::Function& e = st.equations;
  if (e.n_in() != 4 || e.n_out() != 2 || e.nnz_in(0) != 1 || e.nnz_in(2) != nlp.stage_w ||
      e.nnz_out(0) != 1 || e.nnz_out(1) != nlp.stage_g)
    fail("equations must be (k, x, w, q) -> (f, g) of one stage's sizes");
  const int nx = e.nnz_in(1), nq = e.nnz_in(3);
  if (st.x_in_w < 0 || st.x_in_w + nx > nlp.stage_w || st.x0_in_p < 0 ||
      st.x0_in_p + nx > nlp.n_p())
    fail("the state is not inside w and p");
  if (static_cast<int>(st.q_offset.size()) != nq || static_cast<int>(st.q_stride.size()) != nq)
    fail("q_offset and q_stride need one entry per stage parameter");
  for (int i = 0; i < nq; ++i) {
    const auto ui = static_cast<std::size_t>(i);
    if (st.q_offset[ui] < 0 || st.q_stride[ui] < 0 ||
        st.q_offset[ui] + st.q_stride[ui] * (nlp.horizon - 1) >= nlp.n_p())
      fail("stage parameter " + std::to_string(i) + " is outside p");
  }
  const auto sw = static_cast<std::size_t>(nlp.stage_w);
  const auto sg = static_cast<std::size_t>(nlp.stage_g);
  if (st.lbw.size() != sw || st.ubw.size() != sw || st.w0.size() != sw || st.lbg.size() != sg ||
      st.ubg.size() != sg)
    fail("bounds and initial guess need one entry per variable and constraint of a stage");
}

}  // namespace

void instantiate_stages(Nlp& nlp,
                        const std::function<std::vector<codegen::Expr>(int k)>& variables) {
  if (!nlp.stage) throw std::logic_error("Nlp '" + nlp.name + "': no stage to instantiate");
  check_stage(nlp);
  const Stage& st = *nlp.stage;
  const int nx = st.equations.nnz_in(1);
  const auto p_at = [&](int i) { return nlp.p[static_cast<std::size_t>(i)]; };
  std::vector<codegen::Expr> x(nlp.p.begin() + st.x0_in_p, nlp.p.begin() + st.x0_in_p + nx);
  for (int k = 0; k < nlp.horizon; ++k) {
    const std::vector<codegen::Expr> w = variables(k);
    if (static_cast<int>(w.size()) != nlp.stage_w)
      throw std::logic_error("Nlp '" + nlp.name + "': stage " + std::to_string(k) + " has " +
                             std::to_string(w.size()) + " variables");
    std::vector<codegen::Expr> q;
    q.reserve(st.q_offset.size());
    for (std::size_t i = 0; i < st.q_offset.size(); ++i)
      q.push_back(p_at(st.q_offset[i] + st.q_stride[i] * k));
    const auto out = st.equations.call({{codegen::Expr(k)}, x, w, q});
    nlp.w.insert(nlp.w.end(), w.begin(), w.end());
    nlp.lbw.insert(nlp.lbw.end(), st.lbw.begin(), st.lbw.end());
    nlp.ubw.insert(nlp.ubw.end(), st.ubw.begin(), st.ubw.end());
    nlp.w0.insert(nlp.w0.end(), st.w0.begin(), st.w0.end());
    nlp.f += out[0][0];
    nlp.g.insert(nlp.g.end(), out[1].begin(), out[1].end());
    nlp.lbg.insert(nlp.lbg.end(), st.lbg.begin(), st.lbg.end());
    nlp.ubg.insert(nlp.ubg.end(), st.ubg.begin(), st.ubg.end());
    x.assign(w.begin() + st.x_in_w, w.begin() + st.x_in_w + nx);
  }
}

void Nlp::check() const {
  auto fail = [&](const std::string& why) { throw std::logic_error("Nlp '" + name + "': " + why); };
  if (lbw.size() != w.size() || ubw.size() != w.size()) fail("variable bounds do not match w");
  if (lbg.size() != g.size() || ubg.size() != g.size()) fail("constraint bounds do not match g");
  if (w0.size() != w.size()) fail("initial guess does not match w");
  if (horizon * stage_w != n_w() || horizon * stage_g != n_g())
    fail("stage sizes do not match the horizon");
  check_layout(*this, "w", w_layout, n_w());
  check_layout(*this, "g", g_layout, n_g());
  check_layout(*this, "p", p_layout, n_p());
  if (stage) check_stage(*this);
}

}  // namespace rmpc::nlp
