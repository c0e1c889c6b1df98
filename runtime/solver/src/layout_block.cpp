#include "rmpc/solver/layout_block.h"

#include <stdexcept>

namespace rmpc::solver {

int LayoutBlock::at(int k, int i) const {
  // The message is built only on the way out: at() runs on every sample of a controller.
  auto outside = [&](const char* what, int index, int count) {
    return std::out_of_range(std::string(1, vector) + " block '" + name + "': " + what + " " +
                             std::to_string(index) + " is outside 0 .. " +
                             std::to_string(count - 1));
  };
  if (k < 0 || k >= stages) throw outside("stage", k, stages);
  if (i < 0 || i >= size) throw outside("element", i, size);
  return offset + stride * k + i;
}

}  // namespace rmpc::solver
