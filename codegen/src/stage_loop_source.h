// The C definition of a StageLoop, for CodeGenerator::add_loop.
#pragma once

#include <string>

#include "rmpc/codegen/function.h"
#include "rmpc/codegen/stage_loop.h"

namespace rmpc::codegen {

struct StageLoopSource {
  std::string definition;  // the tables, then the function
  int work_size = 0;
};

// signature: the loop's name, inputs and output; stage: the stage function with stage_work_size
// its SZ_W. Throws std::invalid_argument, naming the loop, when the description does not fit
// them or the stages' nonzeros do not repeat.
StageLoopSource stage_loop_source(const Function& signature, const Function& stage,
                                  int stage_work_size, const StageLoop& loop,
                                  const std::string& prefix, const std::string& real);

}  // namespace rmpc::codegen
