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

}  // namespace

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
}

}  // namespace rmpc::nlp
