// Algorithm: a function's flat, topologically sorted instruction list, the one structure the
// interpreter and the C emitter walk. Leaves are not instructions: an operand names a work slot,
// an input element or an entry of the constant pool directly. Work slots are assigned by
// liveness, so a slot is reused as soon as the value it holds has had its last use.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "rmpc/codegen/expr.h"

namespace rmpc::codegen {

struct Operand {
  enum class Kind : std::uint8_t { kWork, kInput, kConstant };
  Kind kind = Kind::kWork;
  std::int32_t index = 0;    // work slot, input number or constant-pool position
  std::int32_t element = 0;  // nonzero of the input (kInput only)
};

struct Instruction {
  enum class Kind : std::uint8_t { kCompute, kOutput };
  Kind kind = Kind::kCompute;
  Op op = Op::kAdd;          // kCompute: the operation
  std::int32_t dest = 0;     // kCompute: work slot; kOutput: output number
  std::int32_t element = 0;  // kOutput: nonzero of the output
  Operand arg[2];            // kOutput copies arg[0]
};

struct Algorithm {
  std::vector<Instruction> instructions;
  std::vector<double> constants;  // deduplicated, in order of first use
  int work_size = 0;              // slots the work array needs
  int n_operations = 0;           // kCompute instructions

  // inputs[i][k]: the k-th nonzero of input i (must be symbols); outputs[j][k] likewise.
  // Throws std::invalid_argument naming the symbol if an output depends on a symbol that is not
  // among the inputs. With reuse_slots false every operation gets its own slot (a reference
  // for testing the liveness pass).
  // output_names, when given, name the outputs in error messages.
  static Algorithm build(const std::vector<std::vector<Expr>>& inputs,
                         const std::vector<std::vector<Expr>>& outputs, bool reuse_slots = true,
                         const std::vector<std::string>& output_names = {});
};

}  // namespace rmpc::codegen
