// CodeGenerator: writes a set of Functions as one C99 source and header. The C has no heap, no
// mutable globals and no dependency beyond <math.h>; each function follows one calling
// convention,
//   int <prefix><name>(const real_t** arg, real_t** res, real_t* w);
// with its work size, inputs, outputs and their compressed-column sparsity queryable, and the
// sizes also as macros so firmware can allocate statically. The body is the function's
// Algorithm, straight-line, one statement per instruction; in double precision the sine and
// cosine of one operand are one call of the package's <prefix>sin_cos. Output is deterministic.
#pragma once

#include <filesystem>
#include <string>
#include <vector>

#include "rmpc/codegen/function.h"
#include "rmpc/codegen/stage_loop.h"

namespace rmpc::codegen {

struct CodeGenOptions {
  enum class Real { kDouble, kFloat };
  std::string prefix;             // prepended to every C symbol, e.g. "arm_"; may be empty
  Real real = Real::kDouble;      // real_t of the generated code
  std::vector<std::string> note;  // lines for the banner, e.g. the command that generated it
};

class CodeGenerator {
 public:
  // basename: the files are <basename>.c and <basename>.h. Throws std::invalid_argument when
  // basename or the prefix cannot form C identifiers.
  CodeGenerator(std::string basename, CodeGenOptions options);

  // Throws std::invalid_argument for a function name that is not a C identifier or is added
  // twice.
  void add(const Function& f);
  // A function written by hand in C: signature gives the name, inputs, outputs and their
  // sparsity (its own body is ignored), work_size the SZ_W of the hand-written code, and
  // definition the C text emitted in place of the function's body (file-scope static const
  // tables may precede the definition of <prefix><name>). Same checks as add().
  void add_custom(const Function& signature, int work_size, std::string definition);
  // A loop over the stages of a function (StageLoop): signature gives the name, inputs, one
  // output and its sparsity (its own body is ignored); loop.stage names a function added before.
  // Throws std::invalid_argument when that function is missing or the description does not fit
  // it and the signature; same checks as add() otherwise.
  void add_loop(const Function& signature, const StageLoop& loop);

  // Constant data beside the functions (bounds, layouts): a const array <prefix><name> with its
  // size as the macro <PREFIX><NAME>_SIZE, or a macro <PREFIX><NAME>. Names must be C
  // identifiers and unique within the package.
  void add_array(const std::string& name, const std::vector<double>& values,
                 const std::string& comment = "");
  void add_array(const std::string& name, const std::vector<int>& values,
                 const std::string& comment = "");
  void add_strings(const std::string& name, const std::vector<std::string>& values,
                   const std::string& comment = "");
  void add_define(const std::string& name, long value, const std::string& comment = "");
  // A function-like macro <PREFIX><NAME>(k) for (offset + stride * (k)): where the k-th repeat
  // of a block starts, e.g. a stage's variables in w.
  void add_indexed_define(const std::string& name, long offset, long stride,
                          const std::string& comment = "");

  std::string header() const;
  std::string source() const;
  // Writes both files into dir (created if missing), both or neither (io::OutputFiles): throws
  // std::runtime_error naming the file when one cannot be written, leaving dir as it was.
  void write(const std::filesystem::path& dir) const;

  const std::string& basename() const { return basename_; }
  const std::vector<Function>& functions() const { return functions_; }
  std::string real_type() const { return options_.prefix + "real_t"; }

 private:
  std::string basename_;
  CodeGenOptions options_;
  std::vector<Function> functions_;
  struct Custom {
    int work_size = 0;
    std::string definition;
  };
  std::vector<Custom> custom_;  // parallel to functions_; empty definition: generated body
  struct Data {
    std::string name, comment;
    enum class Kind { kReal, kInt, kString, kDefine, kIndexed } kind;
    std::vector<std::string> items;  // C spellings of the values
  };
  void add_data(Data d);
  std::string macro(const Data& d) const;  // the macro d defines: <NAME>, <NAME>_SIZE or <NAME>(k)
  std::string data_type(Data::Kind kind) const;
  std::vector<Data> data_;
};

}  // namespace rmpc::codegen
