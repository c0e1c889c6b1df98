#include "rmpc/codegen/code_generator.h"

#include <fmt/format.h>

#include <cctype>
#include <charconv>
#include <cmath>
#include <map>
#include <set>
#include <stdexcept>

#include "rmpc/io/output_files.h"
#include "stage_loop_source.h"

namespace rmpc::codegen {
namespace {

// ASCII only, whatever the locale.
bool is_identifier(const std::string& s, bool allow_empty) {
  auto alpha = [](char c) { return (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || c == '_'; };
  if (s.empty()) return allow_empty;
  if (!alpha(s[0])) return false;
  for (char c : s)
    if (!alpha(c) && !(c >= '0' && c <= '9')) return false;
  return true;
}

// Names a generated symbol must not take: C99 keywords, the identifiers of <math.h> (which the
// source includes, and whose names are reserved for external linkage anyway) and identifiers
// reserved to the implementation in every scope (__x, _X).
bool is_reserved(const std::string& s) {
  static const std::set<std::string, std::less<>> kReserved = [] {
    std::set<std::string, std::less<>> r = {
        // C99 keywords
        "auto", "break", "case", "char", "const", "continue", "default", "do", "double", "else",
        "enum", "extern", "float", "for", "goto", "if", "inline", "int", "long", "register",
        "restrict", "return", "short", "signed", "sizeof", "static", "struct", "switch", "typedef",
        "union", "unsigned", "void", "volatile", "while",
        // <math.h> macros and types
        "HUGE_VAL", "HUGE_VALF", "HUGE_VALL", "INFINITY", "NAN", "FP_INFINITE", "FP_NAN",
        "FP_NORMAL", "FP_SUBNORMAL", "FP_ZERO", "FP_FAST_FMA", "FP_FAST_FMAF", "FP_FAST_FMAL",
        "FP_ILOGB0", "FP_ILOGBNAN", "MATH_ERRNO", "MATH_ERREXCEPT", "math_errhandling", "float_t",
        "double_t", "fpclassify", "isfinite", "isinf", "isnan", "isnormal", "signbit", "isgreater",
        "isgreaterequal", "isless", "islessequal", "islessgreater", "isunordered"};
    // <math.h> functions, each also with the f and l suffixes
    for (const char* f :
         {"acos",     "asin",   "atan",      "atan2",      "cos",    "sin",       "tan",
          "acosh",    "asinh",  "atanh",     "cosh",       "sinh",   "tanh",      "exp",
          "exp2",     "expm1",  "frexp",     "ilogb",      "ldexp",  "log",       "log10",
          "log1p",    "log2",   "logb",      "modf",       "scalbn", "scalbln",   "cbrt",
          "fabs",     "hypot",  "pow",       "sqrt",       "erf",    "erfc",      "lgamma",
          "tgamma",   "ceil",   "floor",     "nearbyint",  "rint",   "lrint",     "llrint",
          "round",    "lround", "llround",   "trunc",      "fmod",   "remainder", "remquo",
          "copysign", "nan",    "nextafter", "nexttoward", "fdim",   "fmax",      "fmin",
          "fma"}) {
      r.insert(f);
      r.insert(std::string(f) + 'f');
      r.insert(std::string(f) + 'l');
    }
    return r;
  }();
  if (s.size() >= 2 && s[0] == '_' && (s[1] == '_' || (s[1] >= 'A' && s[1] <= 'Z'))) return true;
  return kReserved.count(s) != 0;
}

std::string upper(std::string s) {
  for (char& c : s) c = static_cast<char>(std::toupper(static_cast<unsigned char>(c)));
  return s;
}

// A C string literal; '?' is escaped so that no trigraph can form.
std::string c_string(const std::string& s) {
  std::string out = "\"";
  for (char c : s) {
    if (c == '"' || c == '\\' || c == '?') out += '\\';
    if (std::isprint(static_cast<unsigned char>(c)))
      out += c;
    else
      out += fmt::format("\\{:03o}", static_cast<unsigned char>(c));
  }
  return out + "\"";
}

// Text that is safe inside a /* */ comment: printable ASCII only, and no "*/", "/*" or trigraph
// can form (a space is put between the two characters).
std::string comment_text(const std::string& s) {
  std::string out;
  for (char c : s) {
    const char d = std::isprint(static_cast<unsigned char>(c)) ? c : ' ';
    if (!out.empty()) {
      const char prev = out.back();
      if ((prev == '*' && d == '/') || (prev == '/' && d == '*') || (prev == '?' && d == '?'))
        out += ' ';
    }
    out += d;
  }
  return out;
}

// Shortest literal that reads back as the same value, in the generated precision. Infinities
// and NaN come from <math.h>; in double precision they are cast explicitly, since NAN and
// INFINITY are floats (-Wdouble-promotion).
std::string literal(double v, bool single) {
  if (single && !std::isnan(v)) v = static_cast<float>(v);  // may overflow to infinity
  if (std::isnan(v)) return single ? "NAN" : "((double)NAN)";
  if (std::isinf(v)) {
    const char* inf = single ? "INFINITY" : "HUGE_VAL";
    return v > 0 ? inf : fmt::format("(-{})", inf);
  }
  char buf[64];
  auto r = single ? std::to_chars(buf, buf + sizeof buf, static_cast<float>(v))
                  : std::to_chars(buf, buf + sizeof buf, v);
  std::string s(buf, r.ptr);
  if (s.find_first_of(".e") == std::string::npos) s += ".0";
  if (single) s += 'f';
  return std::signbit(v) ? "(" + s + ")" : s;
}

constexpr int kSlotsPerLine = 16;

// The package's own sine-and-cosine function (double precision): <prefix>sin_cos.
std::string sin_cos_name(const std::string& prefix) {
  return prefix + "sin_cos";
}

// Its definition. The sine and cosine of one argument share one reduction by pi/2, to r in
// [-pi/4, pi/4], and then evaluate sin r = r + r^3 P(r^2) and cos r = 1 - r^2/2 + r^4 Q(r^2), P
// and Q of degree 5 fitted to them in high precision (Chebyshev fits, errors below 0.1 ulp of
// the results): within 2 ulps of the correctly rounded values, as the tests check against
// <math.h>. k = x 2/pi rounded to an integer by adding and subtracting 1.5 * 2^52 (the cast rounds
// to double, so C99's rules for excess precision keep it exact); pi/2 is split into parts of 33,
// 33 and 53 bits, so that k times the first two is exact and x - k * part1 is exact (Sterbenz).
// Tiny arguments (where sin x rounds to x), |x| >= 256 and non-finite ones go to <math.h>.
// A static function, not a macro: the compiler decides whether to inline it.
std::string sin_cos_definition(const std::string& name) {
  return fmt::format(
      R"(static void {}(double x, double* s, double* c) {{
  const double ax = fabs(x);
  int n;
  unsigned q;
  double k, r, z, z2, z4, ps, pc, sr, cr, sq, cq;
  if (!(ax >= 7.450580596923828e-09 && ax < 256.0)) {{
    *s = sin(x);
    *c = cos(x);
    return;
  }}
  k = (double)(x * 0.63661977236758138 + 6755399441055744.0) - 6755399441055744.0;
  n = (int)k;
  r = ((x - k * 1.5707963267341256) - k * 6.077100506303966e-11) - k * 2.0222662487959506e-21;
  z = r * r;
  z2 = z * z;
  z4 = z2 * z2;
  ps = (-0.16666666666666666 + z * 0.008333333333330948) +
       z2 * (-0.00019841269836756774 + z * 2.7557316101617874e-06) +
       z4 * (-2.505113165023518e-08 + z * 1.5918115263265974e-10);
  pc = (0.041666666666666664 + z * -0.0013888888888887398) +
       z2 * (2.480158729876456e-05 + z * -2.7557317271145144e-07) +
       z4 * (2.087614614655861e-09 + z * -1.1382623647474604e-11);
  sr = r + (r * z) * ps;
  cr = (1.0 - 0.5 * z) + z2 * pc;
  q = (unsigned)n & 3u;
  sq = (q & 1u) ? cr : sr;
  cq = (q & 1u) ? sr : cr;
  *s = (q & 2u) ? -sq : sq;
  *c = ((q + 1u) & 2u) ? -cq : cq;
}}

)",
      name);
}

// Whether instructions k and k + 1 are the sine and the cosine (in either order) of one operand:
// emission puts such pairs side by side (Algorithm::build).
bool is_sin_cos_pair(const std::vector<Instruction>& ins, std::size_t k) {
  if (k + 1 >= ins.size()) return false;
  const Instruction& a = ins[k];
  const Instruction& b = ins[k + 1];
  if (a.kind != Instruction::Kind::kCompute || b.kind != Instruction::Kind::kCompute) return false;
  const bool sc = a.op == Op::kSin && b.op == Op::kCos, cs = a.op == Op::kCos && b.op == Op::kSin;
  return (sc || cs) && a.arg[0].kind == b.arg[0].kind && a.arg[0].index == b.arg[0].index &&
         a.arg[0].element == b.arg[0].element;
}

bool has_sin_cos_pair(const Algorithm& alg) {
  for (std::size_t k = 0; k < alg.instructions.size(); ++k)
    if (is_sin_cos_pair(alg.instructions, k)) return true;
  return false;
}

class FunctionWriter {
 public:
  FunctionWriter(const Function& f, const CodeGenOptions& o, std::string real)
      : f_(f),
        single_(o.real == CodeGenOptions::Real::kFloat),
        real_(std::move(real)),
        cname_(o.prefix + f.name()),
        sin_cos_(sin_cos_name(o.prefix)) {}

  std::string operand(const Operand& a) const {
    switch (a.kind) {
      case Operand::Kind::kWork:
        return fmt::format("t{}", a.index);
      case Operand::Kind::kInput:
        return fmt::format("a{}[{}]", a.index, a.element);
      case Operand::Kind::kConstant:
        return literal(f_.algorithm().constants[static_cast<std::size_t>(a.index)], single_);
    }
    return "";
  }

  std::string expression(const Instruction& ins) const {
    const OpInfo& oi = info(ins.op);
    const std::string x = operand(ins.arg[0]);
    const std::string y = oi.arity == 2 ? operand(ins.arg[1]) : "";
    switch (oi.form) {
      case CForm::kInfix:
        return fmt::format("{} {} {}", x, oi.c, y);
      case CForm::kPrefix:
        return fmt::format("{}{}", oi.c, x);
      case CForm::kCall:
        return oi.arity == 2 ? fmt::format("{}{}({}, {})", oi.c, single_ ? "f" : "", x, y)
                             : fmt::format("{}{}({})", oi.c, single_ ? "f" : "", x);
      case CForm::kSquare:
        return fmt::format("{} * {}", x, x);
      case CForm::kCompare:
        return fmt::format("({})({} {} {})", real_, x, oi.c, y);
      case CForm::kLogic:
        return fmt::format("({})({} != 0 {} {} != 0)", real_, x, oi.c, y);
      case CForm::kNot:
        return fmt::format("({})({} == 0)", real_, x);
      case CForm::kSign:
        return fmt::format("({})(({} > 0) - ({} < 0))", real_, x, x);
      case CForm::kIfElseZero:
        return fmt::format("({} != 0 ? {} : 0)", x, y);
      case CForm::kLeaf:
        break;
    }
    throw std::logic_error("CodeGenerator: cannot emit '" + std::string(oi.name) + "'");
  }

  void body(fmt::memory_buffer& out) const {
    const Algorithm& alg = f_.algorithm();
    std::vector<char> in_used(static_cast<std::size_t>(f_.n_in()), 0);
    std::vector<char> out_used(static_cast<std::size_t>(f_.n_out()), 0);
    for (const Instruction& ins : alg.instructions) {
      const bool output = ins.kind == Instruction::Kind::kOutput;
      const int n_args = output ? 1 : info(ins.op).arity;
      for (int a = 0; a < n_args; ++a)
        if (ins.arg[a].kind == Operand::Kind::kInput)
          in_used[static_cast<std::size_t>(ins.arg[a].index)] = 1;
      if (output) out_used[static_cast<std::size_t>(ins.dest)] = 1;
    }
    auto out_it = std::back_inserter(out);
    fmt::format_to(out_it, "int {}(const {}** arg, {}** res, {}* w) {{\n", cname_, real_, real_,
                   real_);
    bool any_in = false, any_out = false;
    for (int i = 0; i < f_.n_in(); ++i)
      if (in_used[static_cast<std::size_t>(i)]) {
        fmt::format_to(out_it, "  const {}* a{} = arg[{}];\n", real_, i, i);
        any_in = true;
      }
    for (int j = 0; j < f_.n_out(); ++j)
      if (out_used[static_cast<std::size_t>(j)]) {
        fmt::format_to(out_it, "  {}* r{} = res[{}];\n", real_, j, j);
        any_out = true;
      }
    if (!any_in) fmt::format_to(out_it, "  (void)arg;\n");
    if (!any_out) fmt::format_to(out_it, "  (void)res;\n");
    // The slots are locals, not the work array: a store through an output pointer could alias
    // w, so the compiler would have to reload every slot after it; locals stay in registers.
    fmt::format_to(out_it, "  (void)w;\n");
    for (int k = 0; k < alg.work_size; k += kSlotsPerLine) {
      fmt::format_to(out_it, "  {} ", real_);
      for (int j = k; j < std::min(alg.work_size, k + kSlotsPerLine); ++j)
        fmt::format_to(out_it, "{}t{}", j > k ? ", " : "", j);
      fmt::format_to(out_it, ";\n");
    }
    for (std::size_t k = 0; k < alg.instructions.size(); ++k) {
      const Instruction& ins = alg.instructions[k];
      if (!single_ && is_sin_cos_pair(alg.instructions, k)) {
        const Instruction& other = alg.instructions[k + 1];
        const bool sin_first = ins.op == Op::kSin;
        fmt::format_to(out_it, "  {}({}, &t{}, &t{});\n", sin_cos_, operand(ins.arg[0]),
                       sin_first ? ins.dest : other.dest, sin_first ? other.dest : ins.dest);
        ++k;
      } else if (ins.kind == Instruction::Kind::kOutput) {
        fmt::format_to(out_it, "  if (r{}) r{}[{}] = {};\n", ins.dest, ins.dest, ins.element,
                       operand(ins.arg[0]));
      } else {
        fmt::format_to(out_it, "  t{} = {};\n", ins.dest, expression(ins));
      }
    }
    fmt::format_to(out_it, "  return 0;\n}}\n\n");
  }

 private:
  const Function& f_;
  bool single_;
  std::string real_;
  std::string cname_;
  std::string sin_cos_;
};

int work_macro_value(int work_size) {
  return work_size > 0 ? work_size : 1;
}

std::string include_guard(const std::string& prefix, const std::string& basename) {
  return upper(prefix + basename) + "_H";
}

// The file-scope sparsity arrays of source() are <prefix>sp<k>.
bool is_sparsity_array(const std::string& id, const std::string& prefix) {
  const std::string stem = prefix + "sp";
  if (id.size() <= stem.size() || id.compare(0, stem.size(), stem) != 0) return false;
  for (std::size_t i = stem.size(); i < id.size(); ++i)
    if (id[i] < '0' || id[i] > '9') return false;
  return true;
}

// Every identifier and macro a function puts into the package, as header() writes them.
std::vector<std::string> function_symbols(const std::string& prefix, const Function& f) {
  const std::string c = prefix + f.name(), m = upper(c);
  std::vector<std::string> s{c};
  for (const char* q :
       {"_work_size", "_n_in", "_n_out", "_name_in", "_name_out", "_sparsity_in", "_sparsity_out"})
    s.push_back(c + q);
  for (const char* q : {"_SZ_W", "_N_IN", "_N_OUT"}) s.push_back(m + q);
  for (int i = 0; i < f.n_in(); ++i) s.push_back(fmt::format("{}_NNZ_IN_{}", m, i));
  for (int j = 0; j < f.n_out(); ++j) s.push_back(fmt::format("{}_NNZ_OUT_{}", m, j));
  return s;
}

}  // namespace

CodeGenerator::CodeGenerator(std::string basename, CodeGenOptions options)
    : basename_(std::move(basename)), options_(std::move(options)) {
  if (!is_identifier(basename_, false))
    throw std::invalid_argument("CodeGenerator: file name '" + basename_ +
                                "' must be a C identifier");
  if (!is_identifier(options_.prefix, true) || is_reserved(options_.prefix + "real_t"))
    throw std::invalid_argument("CodeGenerator: prefix '" + options_.prefix +
                                "' must be a C identifier not reserved to the implementation");
}

void CodeGenerator::add(const Function& f) {
  if (!is_identifier(f.name(), false))
    throw std::invalid_argument("CodeGenerator: function name '" + f.name() +
                                "' is not a C identifier");
  for (const auto& g : functions_)
    if (g.name() == f.name())
      throw std::invalid_argument("CodeGenerator: function '" + f.name() + "' added twice");
  // The C symbols and macros of the new function must not clash with C, <math.h>, the package's
  // own names or those of the functions already added (macros are upper case, so "f" and "F"
  // clash through F_SZ_W).
  const std::string& prefix = options_.prefix;
  const std::vector<std::string> symbols = function_symbols(prefix, f);
  auto fail = [&](const std::string& id, const std::string& why) {
    throw std::invalid_argument("CodeGenerator: function '" + f.name() + "' would define '" + id +
                                "', " + why);
  };
  for (const std::string& id : symbols) {
    if (is_reserved(id)) fail(id, "a name reserved by C or <math.h>");
    if (id == real_type()) fail(id, "the package's real type");
    if (id == include_guard(prefix, basename_)) fail(id, "the package's include guard");
    if (is_sparsity_array(id, prefix)) fail(id, "the name of a sparsity pattern");
    if (id == sin_cos_name(prefix)) fail(id, "the package's sine and cosine function");
  }
  const std::set<std::string> mine(symbols.begin(), symbols.end());
  for (const auto& g : functions_)
    for (const std::string& id : function_symbols(prefix, g))
      if (mine.count(id)) fail(id, "which function '" + g.name() + "' defines too");
  for (const auto& d : data_)
    if (mine.count(prefix + d.name)) fail(prefix + d.name, "which data of the package defines too");
  functions_.push_back(f);
  custom_.push_back({0, ""});  // emitted functions keep their slots in locals
}

void CodeGenerator::add_custom(const Function& signature, int work_size, std::string definition) {
  if (work_size < 0 || definition.empty())
    throw std::invalid_argument("CodeGenerator: custom function '" + signature.name() +
                                "' needs a work size >= 0 and a definition");
  add(signature);
  custom_.back() = {work_size, std::move(definition)};
}

void CodeGenerator::add_loop(const Function& signature, const StageLoop& loop) {
  for (std::size_t k = 0; k < functions_.size(); ++k)
    if (functions_[k].name() == loop.stage) {
      StageLoopSource c =
          stage_loop_source(signature, functions_[k], work_macro_value(custom_[k].work_size), loop,
                            options_.prefix, real_type());
      add_custom(signature, c.work_size, std::move(c.definition));
      return;
    }
  throw std::invalid_argument("CodeGenerator: loop '" + signature.name() + "' calls '" +
                              loop.stage + "', which is not in the package");
}

std::string CodeGenerator::data_type(Data::Kind kind) const {
  switch (kind) {
    case Data::Kind::kReal:
      return real_type();
    case Data::Kind::kInt:
      return "int";
    case Data::Kind::kString:
      return "char* const";
    case Data::Kind::kDefine:
    case Data::Kind::kIndexed:
      break;
  }
  return "";
}

std::string CodeGenerator::macro(const Data& d) const {
  const bool array = d.kind != Data::Kind::kDefine && d.kind != Data::Kind::kIndexed;
  return upper(options_.prefix + d.name) + (array ? "_SIZE" : "");
}

void CodeGenerator::add_data(Data d) {
  if (!is_identifier(d.name, false))
    throw std::invalid_argument("CodeGenerator: data name '" + d.name + "' is not a C identifier");
  if (d.items.empty())  // C has no arrays of length zero
    throw std::invalid_argument("CodeGenerator: data '" + d.name + "' is empty");
  for (const auto& e : data_)
    if (upper(e.name) == upper(d.name))  // macros are upper case: 'n' and 'N' clash
      throw std::invalid_argument("CodeGenerator: data '" + d.name + "' added twice");
  // The array and its macro must not clash with C, the package's own names or a function's.
  const std::string& prefix = options_.prefix;
  const std::string id = prefix + d.name;
  const std::string macro = this->macro(d);
  for (const auto& e : data_)  // e.g. the define X_SIZE and the array x's size
    if (this->macro(e) == macro)
      throw std::invalid_argument("CodeGenerator: data '" + d.name + "' would define '" + macro +
                                  "', which data '" + e.name + "' defines too");
  auto fail = [&](const std::string& why) {
    throw std::invalid_argument("CodeGenerator: data '" + d.name + "' would define '" + id + "', " +
                                why);
  };
  if (is_reserved(id)) fail("a name reserved by C or <math.h>");
  if (id == real_type() || macro == include_guard(prefix, basename_) ||
      is_sparsity_array(id, prefix) || id == sin_cos_name(prefix))
    fail("a name the package uses itself");
  for (const auto& g : functions_)
    for (const std::string& sym : function_symbols(prefix, g))
      if (sym == id || sym == macro) fail("which function '" + g.name() + "' defines too");
  data_.push_back(std::move(d));
}

void CodeGenerator::add_array(const std::string& name, const std::vector<double>& values,
                              const std::string& comment) {
  Data d{name, comment, Data::Kind::kReal, {}};
  for (double v : values)
    d.items.push_back(literal(v, options_.real == CodeGenOptions::Real::kFloat));
  add_data(std::move(d));
}

void CodeGenerator::add_array(const std::string& name, const std::vector<int>& values,
                              const std::string& comment) {
  Data d{name, comment, Data::Kind::kInt, {}};
  for (int v : values) d.items.push_back(std::to_string(v));
  add_data(std::move(d));
}

void CodeGenerator::add_strings(const std::string& name, const std::vector<std::string>& values,
                                const std::string& comment) {
  Data d{name, comment, Data::Kind::kString, {}};
  for (const auto& v : values) d.items.push_back(c_string(v));
  add_data(std::move(d));
}

void CodeGenerator::add_define(const std::string& name, long value, const std::string& comment) {
  add_data({name, comment, Data::Kind::kDefine, {std::to_string(value)}});
}

void CodeGenerator::add_indexed_define(const std::string& name, long offset, long stride,
                                       const std::string& comment) {
  add_data({name, comment, Data::Kind::kIndexed, {std::to_string(offset), std::to_string(stride)}});
}

std::string CodeGenerator::header() const {
  fmt::memory_buffer out;
  auto it = std::back_inserter(out);
  const std::string guard = include_guard(options_.prefix, basename_);
  const std::string real = real_type();
  fmt::format_to(it, "/* {}.h: generated by the rmpc code generator. Do not edit.\n", basename_);
  for (const auto& line : options_.note) fmt::format_to(it, " * {}\n", comment_text(line));
  fmt::format_to(it,
                 " */\n#ifndef {0}\n#define {0}\n\n#ifdef __cplusplus\nextern \"C\" {{\n#endif\n\n",
                 guard);
  fmt::format_to(it, "typedef {} {};\n\n",
                 options_.real == CodeGenOptions::Real::kFloat ? "float" : "double", real);
  for (std::size_t k = 0; k < functions_.size(); ++k) {
    const Function& f = functions_[k];
    const std::string c = options_.prefix + f.name();
    const std::string m = upper(c);
    std::string signature = c + ": ";  // input and output names are free text
    for (int i = 0; i < f.n_in(); ++i)
      signature += fmt::format("{}{}[{}]", i ? ", " : "", f.name_in(i), f.nnz_in(i));
    signature += " -> ";
    for (int j = 0; j < f.n_out(); ++j)
      signature += fmt::format("{}{}[{}x{}, nnz {}]", j ? ", " : "", f.name_out(j),
                               f.sparsity_out(j).rows(), f.sparsity_out(j).cols(), f.nnz_out(j));
    fmt::format_to(it, "/* {} */\n#define {}_SZ_W {}\n#define {}_N_IN {}\n#define {}_N_OUT {}\n",
                   comment_text(signature), m, work_macro_value(custom_[k].work_size), m, f.n_in(),
                   m, f.n_out());
    for (int i = 0; i < f.n_in(); ++i)
      fmt::format_to(it, "#define {}_NNZ_IN_{} {}\n", m, i, f.nnz_in(i));
    for (int j = 0; j < f.n_out(); ++j)
      fmt::format_to(it, "#define {}_NNZ_OUT_{} {}\n", m, j, f.nnz_out(j));
    fmt::format_to(it, "int {0}(const {1}** arg, {1}** res, {1}* w);\n", c, real);
    fmt::format_to(it, "int {0}_work_size(void);\nint {0}_n_in(void);\nint {0}_n_out(void);\n", c);
    fmt::format_to(it, "const char* {0}_name_in(int i);\nconst char* {0}_name_out(int i);\n", c);
    fmt::format_to(
        it, "const int* {0}_sparsity_in(int i);\nconst int* {0}_sparsity_out(int i);\n\n", c);
  }
  for (const Data& d : data_) {
    const std::string m = upper(options_.prefix + d.name);
    if (!d.comment.empty()) fmt::format_to(it, "/* {} */\n", comment_text(d.comment));
    if (d.kind == Data::Kind::kDefine) {
      fmt::format_to(it, "#define {} {}\n", m, d.items.front());
      continue;
    }
    if (d.kind == Data::Kind::kIndexed) {
      const std::string step = d.items[1] == "1" ? "" : d.items[1] + " * ";
      fmt::format_to(it, "#define {}(k) ({} + {}(k))\n", m, d.items[0], step);
      continue;
    }
    fmt::format_to(it, "#define {}_SIZE {}\nextern const {} {}{}[{}];\n", m, d.items.size(),
                   data_type(d.kind), options_.prefix, d.name, d.items.size());
  }
  if (!data_.empty()) fmt::format_to(it, "\n");
  fmt::format_to(it, "#ifdef __cplusplus\n}}\n#endif\n\n#endif /* {} */\n", guard);
  return fmt::to_string(out);
}

std::string CodeGenerator::source() const {
  fmt::memory_buffer out;
  auto it = std::back_inserter(out);
  fmt::format_to(it, "/* {}.c: generated by the rmpc code generator. Do not edit.\n", basename_);
  for (const auto& line : options_.note) fmt::format_to(it, " * {}\n", comment_text(line));
  fmt::format_to(it, " */\n#include \"{}.h\"\n\n#include <math.h>\n\n", basename_);

  // Sparsity patterns, each distinct one once: rows, cols, colind[cols + 1], row[nnz].
  std::map<std::vector<int>, std::string> patterns;
  auto pattern = [&](const Sparsity& sp) -> const std::string& {
    auto [p, added] = patterns.emplace(sp.compressed(), "");
    if (added) {
      p->second = fmt::format("{}sp{}", options_.prefix, patterns.size() - 1);
      fmt::format_to(it, "static const int {}[] = {{{}}};\n", p->second, fmt::join(p->first, ", "));
    }
    return p->second;
  };
  std::vector<std::vector<std::string>> sp_in(functions_.size()), sp_out(functions_.size());
  for (std::size_t k = 0; k < functions_.size(); ++k) {
    const Function& f = functions_[k];
    for (int i = 0; i < f.n_in(); ++i) sp_in[k].push_back(pattern(f.sparsity_in(i)));
    for (int j = 0; j < f.n_out(); ++j) sp_out[k].push_back(pattern(f.sparsity_out(j)));
  }
  fmt::format_to(it, "\n");

  if (options_.real == CodeGenOptions::Real::kDouble) {
    bool pairs = false;
    for (std::size_t k = 0; k < functions_.size() && !pairs; ++k)
      pairs = custom_[k].definition.empty() && has_sin_cos_pair(functions_[k].algorithm());
    if (pairs) fmt::format_to(it, "{}", sin_cos_definition(sin_cos_name(options_.prefix)));
  }

  const std::string real = real_type();
  for (std::size_t k = 0; k < functions_.size(); ++k) {
    const Function& f = functions_[k];
    const std::string c = options_.prefix + f.name();
    const std::string m = upper(c);
    if (custom_[k].definition.empty())
      FunctionWriter(f, options_, real).body(out);
    else
      fmt::format_to(it, "{}\n", custom_[k].definition);
    fmt::format_to(it, "int {}_work_size(void) {{ return {}_SZ_W; }}\n", c, m);
    fmt::format_to(it, "int {}_n_in(void) {{ return {}_N_IN; }}\n", c, m);
    fmt::format_to(it, "int {}_n_out(void) {{ return {}_N_OUT; }}\n", c, m);
    auto table = [&](const char* what, const char* type, int n, auto&& entry) {
      fmt::format_to(it, "{} {}_{}(int i) {{\n  switch (i) {{\n", type, c, what);
      for (int i = 0; i < n; ++i) fmt::format_to(it, "    case {}: return {};\n", i, entry(i));
      fmt::format_to(it, "    default: return 0;\n  }}\n}}\n");
    };
    table("name_in", "const char*", f.n_in(), [&](int i) { return c_string(f.name_in(i)); });
    table("name_out", "const char*", f.n_out(), [&](int j) { return c_string(f.name_out(j)); });
    table("sparsity_in", "const int*", f.n_in(),
          [&](int i) { return sp_in[k][static_cast<std::size_t>(i)]; });
    table("sparsity_out", "const int*", f.n_out(),
          [&](int j) { return sp_out[k][static_cast<std::size_t>(j)]; });
    fmt::format_to(it, "\n");
  }
  for (const Data& d : data_) {
    if (d.kind == Data::Kind::kDefine || d.kind == Data::Kind::kIndexed) continue;
    fmt::format_to(it, "const {} {}{}[{}] = {{{}}};\n", data_type(d.kind), options_.prefix, d.name,
                   d.items.size(), fmt::join(d.items, ", "));
  }
  return fmt::to_string(out);
}

void CodeGenerator::write(const std::filesystem::path& dir) const {
  // Both or neither: a header without its source, or beside an older one, would not build.
  io::OutputFiles out;
  out.create_directories(dir);
  out.write(dir / (basename_ + ".h"), header());
  out.write(dir / (basename_ + ".c"), source());
  out.commit();
}

}  // namespace rmpc::codegen
