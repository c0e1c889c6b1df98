// StageLoop: the declared description of a loop over the stages of a stage-structured function,
// from which CodeGenerator::add_loop emits it. For k = 0 .. stages-1 the loop gathers the inputs
// of a stage function from the global inputs, calls it and adds the nonzeros of its one output
// into the global output, which it zeroes first. The stage function is an ordinary function of
// the package; the loop's C is fixed text with these tables in it.
#pragma once

#include <string>
#include <vector>

namespace rmpc::codegen {

struct StageLoop {
  // Where one element of the stage function's inputs comes from at stage k: element
  // offset + stride k of global input arg, or with arg = kStageIndex the number k itself. A null
  // global input reads as zeros.
  struct Source {
    int arg = 0;
    int offset = 0;
    int stride = 0;
  };
  static constexpr int kStageIndex = -1;
  // The source at k = 0 and at every later k (the state entering a stage, for one, is a
  // parameter at k = 0 and the previous stage's variable after).
  struct Element {
    Source first, rest;
  };

  std::string stage;  // the stage function, added to the package before the loop
  int stages = 0;
  std::vector<Element> gather;  // one per element of the stage function's inputs, in order
  // scatter[k][e]: the nonzero of the global output that the stage output's nonzero e adds to at
  // stage k, or -1 to drop it.
  std::vector<std::vector<int>> scatter;
};

}  // namespace rmpc::codegen
