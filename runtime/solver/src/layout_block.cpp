#include "rmpc/solver/layout_block.h"

#include <stdexcept>

namespace rmpc::solver {

int LayoutBlock::at(int k, int i) const {
  const std::string who = std::string(1, vector) + " block '" + name + "'";
  if (k < 0 || k >= stages)
    throw std::out_of_range(who + ": stage " + std::to_string(k) + " is outside 0 .. " +
                            std::to_string(stages - 1));
  if (i < 0 || i >= size)
    throw std::out_of_range(who + ": element " + std::to_string(i) + " is outside 0 .. " +
                            std::to_string(size - 1));
  return offset + stride * k + i;
}

}  // namespace rmpc::solver
