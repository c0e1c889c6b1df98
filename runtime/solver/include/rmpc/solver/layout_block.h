// LayoutBlock: a named block of a solver package's w, g or p, as its generated header declares it
// (<P>_W_U(k), <P>_P_X0 ...; rmpc/nlp/package_source.h). Per stage (stride > 0) it repeats for
// k = 0 .. horizon - 1, its element i at offset + stride k + i; held once (stride 0), at
// offset + i.
#pragma once

#include <string>

namespace rmpc::solver {

struct LayoutBlock {
  char vector = 'p';  // 'w', 'g' or 'p'
  std::string name;
  int offset = 0;
  int stride = 0;
  int size = 0;
  int stages = 1;  // the horizon for a per-stage block, else 1

  bool per_stage() const { return stride > 0; }
  // The index in its vector of element i of stage k (k = 0 for a block held once). Throws
  // std::out_of_range naming the block when k or i is outside it.
  int at(int k, int i = 0) const;
};

}  // namespace rmpc::solver
