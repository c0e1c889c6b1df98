#include "rmpc/nlp/nlp.h"

#include <stdexcept>

namespace rmpc::nlp {

void Nlp::check() const {
  auto fail = [&](const std::string& why) { throw std::logic_error("Nlp '" + name + "': " + why); };
  if (lbw.size() != w.size() || ubw.size() != w.size()) fail("variable bounds do not match w");
  if (lbg.size() != g.size() || ubg.size() != g.size()) fail("constraint bounds do not match g");
  if (w0.size() != w.size()) fail("initial guess does not match w");
  int next = 0;
  for (const Block& b : p_layout) {
    if (b.offset != next) fail("parameter block '" + b.name + "' does not follow its predecessor");
    next += b.size;
  }
  if (next != n_p()) fail("parameter layout does not cover p");
  if (horizon * stage_w != n_w() || horizon * stage_g != n_g())
    fail("stage sizes do not match the horizon");
}

}  // namespace rmpc::nlp
