// The emitted C against the Function interpreter: every package is written to a scratch
// directory, compiled with each available system C compiler (strict warnings, -Werror) into a
// shared object, loaded with dlopen and evaluated on the same inputs as the interpreter.
#include "rmpc/codegen/code_generator.h"

#include <dlfcn.h>
#include <unistd.h>

#include <algorithm>
#include <bit>
#include <catch2/catch.hpp>
#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <future>
#include <limits>
#include <map>
#include <memory>
#include <random>
#include <set>
#include <sstream>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

#include "chain_rollout.h"
#include "rmpc/codegen/differentiation.h"
#include "rmpc/codegen/expr_num_traits.h"
#include "rmpc/codegen/function.h"
#include "rmpc/model/arm_kinematics.h"

#ifndef RMPC_TEST_GCC
#define RMPC_TEST_GCC ""
#endif
#ifndef RMPC_TEST_CLANG
#define RMPC_TEST_CLANG ""
#endif

namespace {

namespace fs = std::filesystem;
using rmpc::codegen::CodeGenerator;
using rmpc::codegen::CodeGenOptions;
using rmpc::codegen::Expr;
using rmpc::codegen::ExprMatrix;
using rmpc::codegen::Function;
using rmpc::codegen::Op;
using rmpc::codegen::Sparsity;

std::string cat(std::initializer_list<std::string> parts) {
  std::string s;
  for (const auto& p : parts) s += p;
  return s;
}
std::string num(long long v) {
  return std::to_string(v);
}

// ---------------------------------------------------------------------------------------------
// Scratch directory, compilers, shared objects

// A fresh directory under the system temp directory, removed with everything in it at exit.
class ScratchDir {
 public:
  ScratchDir() {
    std::random_device rd;
    for (int attempt = 0;; ++attempt) {
      path_ = fs::temp_directory_path() /
              cat({"rmpc_codegen_test_", num(getpid()), "_", num(rd() & 0xffffff)});
      if (fs::create_directory(path_)) return;
      if (attempt > 100) throw std::runtime_error("cannot create a scratch directory");
    }
  }
  ~ScratchDir() {
    std::error_code ec;
    fs::remove_all(path_, ec);
  }
  ScratchDir(const ScratchDir&) = delete;
  ScratchDir& operator=(const ScratchDir&) = delete;
  const fs::path& path() const { return path_; }

 private:
  fs::path path_;
};

const fs::path& scratch() {
  static ScratchDir dir;
  return dir.path();
}

fs::path subdir(const std::string& name) {
  fs::path p = scratch() / name;
  fs::create_directories(p);
  return p;
}

struct Compiler {
  std::string name, path;
};

// The system C compilers found at configure time. A missing one is reported by the test case
// "C compilers" and skipped everywhere else.
const std::vector<Compiler>& compilers() {
  static const std::vector<Compiler> list = [] {
    std::vector<Compiler> found;
    for (const Compiler& c : {Compiler{"gcc", RMPC_TEST_GCC}, Compiler{"clang", RMPC_TEST_CLANG}})
      if (!c.path.empty() && fs::exists(c.path)) found.push_back(c);
    return found;
  }();
  return list;
}

// Warnings a firmware build would use; -Wvla proves that the size macros are constants.
const char* const kCFlags =
    "-std=c99 -Wall -Wextra -Wpedantic -Werror -O2 -fPIC -shared -Wdouble-promotion -Wshadow "
    "-Wvla -Wstrict-prototypes -Wmissing-prototypes -Wcast-qual -Wconversion -Wundef";

std::string read_text(const fs::path& p) {
  std::ifstream is(p, std::ios::binary);
  std::ostringstream s;
  s << is.rdbuf();
  return s.str();
}

void write_text(const fs::path& p, const std::string& text) {
  std::ofstream os(p, std::ios::binary);
  os << text;
  if (!os) throw std::runtime_error(cat({"cannot write ", p.string()}));
}

struct CompileResult {
  bool ok = false;
  std::string command, log;
};

// Compiles sources (in dir) into dir/<so>; the compiler's output goes to a log next to it.
CompileResult compile(const Compiler& cc, const fs::path& dir,
                      const std::vector<std::string>& sources, const std::string& so,
                      const std::string& extra_flags = "") {
  CompileResult r;
  const fs::path log = dir / cat({so, ".log"});
  r.command = cat({"'", cc.path, "' ", kCFlags, " ", extra_flags, " -I'", dir.string(), "'"});
  for (const auto& s : sources) r.command += cat({" '", (dir / s).string(), "'"});
  r.command += cat({" -o '", (dir / so).string(), "' -lm > '", log.string(), "' 2>&1"});
  r.ok = std::system(r.command.c_str()) == 0;
  r.log = read_text(log);
  if (r.ok && !r.log.empty()) r.ok = false;  // warning-free means no output at all
  return r;
}

class SharedObject {
 public:
  explicit SharedObject(const fs::path& path)
      : handle_(dlopen(path.c_str(), RTLD_NOW | RTLD_LOCAL)) {
    if (!handle_) throw std::runtime_error(cat({"dlopen: ", dlerror()}));
  }
  ~SharedObject() { dlclose(handle_); }
  SharedObject(const SharedObject&) = delete;
  SharedObject& operator=(const SharedObject&) = delete;

  void* raw(const std::string& name) const { return dlsym(handle_, name.c_str()); }
  template <class Fn>
  Fn* get(const std::string& name) const {
    void* p = raw(name);
    if (!p) throw std::runtime_error(cat({"dlsym: no symbol ", name}));
    Fn* f;
    static_assert(sizeof f == sizeof p);
    std::memcpy(&f, &p, sizeof f);  // object to function pointer, as POSIX allows
    return f;
  }

 private:
  void* handle_;
};

template <class T>
using CFunction = int(const T**, T**, T*);
using IntQuery = int();
using NameQuery = const char*(int);
using SparsityQuery = const int*(int);

// A generated package compiled by one compiler and loaded.
struct Library {
  std::string compiler;
  CompileResult result;
  std::unique_ptr<SharedObject> so;
};

// Writes the package into its own directory, adds extra C files, and compiles it with every
// compiler in parallel (two at most, as the machine has two cores).
std::vector<Library> build_libraries(const std::string& dirname, const CodeGenerator& gen,
                                     const std::vector<std::pair<std::string, std::string>>& extra,
                                     const std::string& extra_flags = "") {
  const fs::path dir = subdir(dirname);
  gen.write(dir);
  std::vector<std::string> sources{cat({gen.basename(), ".c"})};
  for (const auto& [name, text] : extra) {
    write_text(dir / name, text);
    sources.push_back(name);
  }
  std::vector<std::future<CompileResult>> jobs;
  for (const Compiler& cc : compilers())
    jobs.push_back(std::async(std::launch::async, [&, cc] {
      return compile(cc, dir, sources, cat({gen.basename(), "_", cc.name, ".so"}), extra_flags);
    }));
  std::vector<Library> libs;
  for (std::size_t k = 0; k < jobs.size(); ++k) {
    Library lib;
    lib.compiler = compilers()[k].name;
    lib.result = jobs[k].get();
    if (lib.result.ok)
      lib.so =
          std::make_unique<SharedObject>(dir / cat({gen.basename(), "_", lib.compiler, ".so"}));
    libs.push_back(std::move(lib));
  }
  return libs;
}

void require_compiled(const Library& lib) {
  INFO("compiler: " << lib.compiler << "\ncommand: " << lib.result.command << "\noutput:\n"
                    << lib.result.log);
  REQUIRE(lib.result.ok);
}

// ---------------------------------------------------------------------------------------------
// Comparing the C with the interpreter

constexpr double kGuard = -123456.75;  // exactly representable in float and double
constexpr int kGuardCount = 8;

// Inputs uniform in [lo, hi], already rounded to T so that both sides see the same values.
template <class T>
std::vector<std::vector<double>> random_args(const Function& f, std::mt19937& rng, double lo,
                                             double hi) {
  std::uniform_real_distribution<double> u(lo, hi);
  std::vector<std::vector<double>> args;
  for (int i = 0; i < f.n_in(); ++i) {
    std::vector<double> a(static_cast<std::size_t>(f.nnz_in(i)));
    for (double& v : a) v = static_cast<double>(static_cast<T>(u(rng)));
    args.push_back(a);
  }
  return args;
}

// Outcome of one call of the C: its return code, its outputs (or empty for a null res entry)
// and whether it wrote outside its buffers.
template <class T>
struct CallResult {
  int rc = -1;
  std::vector<std::vector<double>> out;
  bool overran = false;
};

// Calls the C with exactly work_size() slots and exact output buffers, each followed by guard
// values that must survive (the .so is not instrumented by AddressSanitizer).
template <class T>
CallResult<T> call_c(const Function& f, CFunction<T>* cf,
                     const std::vector<std::vector<double>>& args,
                     const std::vector<bool>& want = {}) {
  std::vector<std::vector<T>> in;
  std::vector<const T*> arg;
  for (const auto& a : args) {
    in.emplace_back(a.begin(), a.end());
    in.back().resize(a.size() + kGuardCount, static_cast<T>(kGuard));
  }
  arg.reserve(in.size());
  for (const auto& a : in) arg.push_back(a.data());
  std::vector<std::vector<T>> out;
  std::vector<T*> res;
  out.reserve(static_cast<std::size_t>(f.n_out()));
  for (int j = 0; j < f.n_out(); ++j)
    out.emplace_back(static_cast<std::size_t>(f.nnz_out(j)) + kGuardCount, static_cast<T>(kGuard));
  for (int j = 0; j < f.n_out(); ++j) {
    const bool on = want.empty() || want[static_cast<std::size_t>(j)];
    res.push_back(on ? out[static_cast<std::size_t>(j)].data() : nullptr);
  }
  std::vector<T> w(static_cast<std::size_t>(f.work_size() + kGuardCount), static_cast<T>(kGuard));
  CallResult<T> r;
  r.rc = cf(arg.data(), res.data(), w.data());
  auto guards_intact = [](const std::vector<T>& v, std::size_t from) {
    for (std::size_t k = from; k < v.size(); ++k)
      if (v[k] != static_cast<T>(kGuard)) return false;
    return true;
  };
  r.overran = !guards_intact(w, static_cast<std::size_t>(f.work_size()));
  for (std::size_t i = 0; i < in.size(); ++i)
    if (!guards_intact(in[i], args[i].size())) r.overran = true;
  for (int j = 0; j < f.n_out(); ++j) {
    const auto& o = out[static_cast<std::size_t>(j)];
    const auto nnz = static_cast<std::size_t>(f.nnz_out(j));
    if (!res[static_cast<std::size_t>(j)]) {
      // Skipped: untouched.
      if (!guards_intact(o, 0)) r.overran = true;
      r.out.emplace_back();
      continue;
    }
    if (!guards_intact(o, nnz)) r.overran = true;
    r.out.emplace_back(o.begin(), o.begin() + static_cast<std::ptrdiff_t>(nnz));
  }
  return r;
}

// |c - r| <= rtol * max(|r|, floor): floor = 0 asks for plain relative agreement; otherwise floor
// is the output's largest magnitude, as cancellation makes small entries lose their relative
// accuracy: in single precision, and in double precision where the C's sines and cosines (within
// 2 ulps of <math.h>'s, which the interpreter calls) feed a Jacobian entry that cancels to zero.
struct Mismatch {
  int output = -1, element = -1;
  double c = 0, ref = 0;
};

Mismatch compare(const std::vector<std::vector<double>>& c,
                 const std::vector<std::vector<double>>& ref, double rtol, bool normwise) {
  for (std::size_t j = 0; j < ref.size(); ++j) {
    double scale = 0;
    if (normwise)
      for (double v : ref[j]) scale = std::max(scale, std::fabs(v));
    for (std::size_t k = 0; k < ref[j].size(); ++k) {
      const double a = c[j][k], b = ref[j][k];
      if (a == b || (std::isnan(a) && std::isnan(b))) continue;
      if (std::fabs(a - b) <= rtol * std::max(std::fabs(b), scale)) continue;
      return {static_cast<int>(j), static_cast<int>(k), a, b};
    }
  }
  return {};
}

template <class T>
void check_function(const Function& f, const SharedObject& so, const std::string& c_name,
                    std::mt19937& rng, int trials, double lo, double hi, double rtol,
                    bool normwise) {
  auto* cf = so.get<CFunction<T>>(c_name);
  for (int t = 0; t < trials; ++t) {
    const auto args = random_args<T>(f, rng, lo, hi);
    const auto ref = f(args);
    const auto r = call_c<T>(f, cf, args);
    INFO("function " << c_name << ", trial " << t);
    REQUIRE(r.rc == 0);
    REQUIRE_FALSE(r.overran);
    const Mismatch m = compare(r.out, ref, rtol, normwise);
    INFO("output '" << (m.output >= 0 ? f.name_out(m.output) : "") << "'[" << m.element << "]: C "
                    << m.c << ", interpreter " << m.ref);
    CHECK(m.output < 0);
  }
}

// ---------------------------------------------------------------------------------------------
// The functions under test

// Random expression DAGs over every operation of the op table, kept inside each operation's
// domain and within a moderate range, so that the comparison is meaningful everywhere.
class RandomExpressions {
 public:
  explicit RandomExpressions(unsigned seed) : rng_(seed) {}

  Function make(const std::string& name, int n_ops) {
    const auto x = rmpc::codegen::to_std(rmpc::codegen::symbols("x", 3));
    const auto y = rmpc::codegen::to_std(rmpc::codegen::symbols("y", 2));
    pool_.clear();
    for (const Expr& e : x) pool_.push_back({e, 2.0});
    for (const Expr& e : y) pool_.push_back({e, 2.0});
    for (double c : {0.5, -1.5, 3.0}) pool_.push_back({Expr(c), std::fabs(c)});
    std::vector<Op> ops;
    for (const auto& oi : rmpc::codegen::kOpTable)
      if (oi.arity > 0) ops.push_back(oi.op);
    for (int i = 0; i < n_ops; ++i) {
      const Op op = i < static_cast<int>(ops.size())
                        ? ops[static_cast<std::size_t>(i)]
                        : ops[std::uniform_int_distribution<std::size_t>(0, ops.size() - 1)(rng_)];
      const Value a = pick();
      const Value b = pick();
      pool_.push_back(apply(op, a, b));
    }
    // Outputs: the newest values, an input and a constant (leaf outputs), and a sparse matrix.
    std::vector<Expr> out;
    for (std::size_t k = pool_.size() - 12; k < pool_.size(); ++k) out.push_back(pool_[k].e);
    out.push_back(x[1]);
    out.push_back(2.5);
    const Sparsity sp = Sparsity::from_triplets(3, 4, {{0, 0}, {2, 1}, {1, 3}, {2, 3}});
    std::vector<Expr> nz;
    nz.reserve(static_cast<std::size_t>(sp.nnz()));
    for (int k = 0; k < sp.nnz(); ++k) nz.push_back(pick().e);
    return Function(name, {{"x", x}, {"y", y}}, {{"out", out}, {"sparse", ExprMatrix(sp, nz)}});
  }

 private:
  struct Value {
    Expr e;
    double bound;  // |value| <= bound for inputs in [-2, 2]
  };

  Value pick() {
    const std::size_t n = pool_.size();
    std::uniform_int_distribution<std::size_t> recent(n - std::min<std::size_t>(n, 6), n - 1);
    std::uniform_int_distribution<std::size_t> any(0, n - 1);
    return std::bernoulli_distribution(0.4)(rng_) ? pool_[recent(rng_)] : pool_[any(rng_)];
  }

  // One case per operation, each with its domain and bound: a table read as one piece.
  Value apply(Op op, const Value& a, const Value& b) {  // NOLINT(readability-function-size)
    using namespace rmpc::codegen;
    const Expr &x = a.e, &y = b.e;
    const double A = a.bound, B = b.bound;
    Value v{Expr(), 0};
    switch (op) {
      case Op::kAdd:
        v = {x + y, A + B};
        break;
      case Op::kSub:
        v = {x - y, A + B};
        break;
      case Op::kMul:
        v = {x * y, A * B};
        break;
      case Op::kDiv:
        v = {x / (sqr(y) + 0.5), 2 * A};
        break;
      case Op::kPow:
        v = std::bernoulli_distribution(0.5)(rng_) ? Value{pow(sqr(x) + 0.5, tanh(y)), A * A + 2}
                                                   : Value{pow(x, 3), A * A * A};
        break;
      case Op::kAtan2:
        v = {atan2(x, y), 3.2};
        break;
      case Op::kFmin:
        v = {fmin(x, y), std::max(A, B)};
        break;
      case Op::kFmax:
        v = {fmax(x, y), std::max(A, B)};
        break;
      case Op::kLt:
        v = {x < y, 1};
        break;
      case Op::kLe:
        v = {x <= y, 1};
        break;
      case Op::kEq:
        v = {x == (std::bernoulli_distribution(0.5)(rng_) ? x : y), 1};
        break;
      case Op::kNe:
        v = {x != (std::bernoulli_distribution(0.5)(rng_) ? x : y), 1};
        break;
      case Op::kAnd:
        v = {x && y, 1};
        break;
      case Op::kOr:
        v = {x || y, 1};
        break;
      case Op::kIfElseZero:
        v = {if_else_zero(std::bernoulli_distribution(0.5)(rng_) ? x : x < y, y), B};
        break;
      case Op::kNeg:
        v = {-x, A};
        break;
      case Op::kSqr:
        v = {sqr(x), A * A};
        break;
      case Op::kSqrt:
        v = {sqrt(abs(x)), std::sqrt(A)};
        break;
      case Op::kSin:
        v = {sin(x), 1};
        break;
      case Op::kCos:
        v = {cos(x), 1};
        break;
      case Op::kTan:
        v = {tan(tanh(x)), 1.6};
        break;
      case Op::kAsin:
        v = {asin(tanh(x)), 1.6};
        break;
      case Op::kAcos:
        v = {acos(tanh(x)), 3.2};
        break;
      case Op::kAtan:
        v = {atan(x), 1.6};
        break;
      case Op::kExp:
        v = {exp(2.0 * tanh(x)), 7.4};
        break;
      case Op::kLog:
        v = {log(abs(x) + 0.5), std::max(0.7, std::log(A + 0.5))};
        break;
      case Op::kTanh:
        v = {tanh(x), 1};
        break;
      case Op::kAbs:
        v = {abs(x), A};
        break;
      case Op::kSign:
        v = {sign(x), 1};
        break;
      case Op::kNot:
        v = {!x, 1};
        break;
      case Op::kConstant:
      case Op::kSymbol:
      case Op::kCount:
        break;
    }
    if (v.bound > 50) v = {atan(v.e), 1.6};  // keep magnitudes moderate
    return v;
  }

  std::mt19937 rng_;
  std::vector<Value> pool_;
};

rmpc::model::LinkLengths arm() {
  return rmpc::model::LinkLengths{};
}

// End effector p(x), tracking cost f, and their derivatives; the Hessian of sigma f + lambda'p.
Function arm_function(const std::string& name) {
  using namespace rmpc::codegen;
  const auto xv = symbols("q", 4);
  const auto tv = symbols("target", 3);
  const Expr sigma = Expr::symbol("sigma");
  const auto lv = symbols("lambda", 3);
  const auto p4 = rmpc::model::end_effector<Expr>(arm(), rmpc::model::Joints<Expr>(xv));
  const Expr f = (p4 - tv).squaredNorm();
  const auto x = to_std(xv), p = to_std(p4), lambda = to_std(lv);
  return Function(name, {{"q", x}, {"target", to_std(tv)}, {"sigma", {sigma}}, {"lambda", lambda}},
                  {{"p", p},
                   {"f", f},
                   {"grad_f", gradient(f, x)},
                   {"jac_p", jacobian(p, x)},
                   {"hess_l", lagrangian_hessian(f, p, x, sigma, lambda)}});
}

Function multiple_shooting_function(const std::string& name, int n) {
  using namespace rmpc::codegen;
  const auto ms = rmpc::testing::multiple_shooting_rollout(n);
  const Expr sigma = Expr::symbol("sigma");
  const auto lambda = to_std(symbols("lambda", static_cast<int>(ms.g.size())));
  return Function(name, {{"w", ms.w}, {"p", ms.p}, {"sigma", {sigma}}, {"lambda", lambda}},
                  {{"f", ms.f},
                   {"g", ms.g},
                   {"grad_f", gradient(ms.f, ms.w)},
                   {"jac_g", jacobian(ms.g, ms.w)},
                   {"hess_l", lagrangian_hessian(ms.f, ms.g, ms.w, sigma, lambda)}});
}

// Corner cases of the calling convention: no work, no inputs, no outputs, a structurally
// empty output.
std::vector<Function> corner_functions() {
  const Expr a = Expr::symbol("a"), b = Expr::symbol("b");
  return {
      Function("copy", {{"a", {a}}, {"b", {b}}},
               {{"ba", std::vector<Expr>{b, a, a}}, {"c", Expr(4.0)}}),
      Function("constant", {}, {{"c", std::vector<Expr>{1.5, -2.0}}}),
      Function("nothing", {{"a", {a}}}, {}),
      Function(
          "empty_out", {{"a", {a}}},
          {{"e", ExprMatrix(Sparsity(2, 2, {0, 0, 0}, {}), std::vector<Expr>{})}, {"s", sin(a)}}),
  };
}

struct Package {
  std::vector<Function> functions;
  std::unique_ptr<CodeGenerator> gen;
};

// Everything the double-precision tests compile, as one package.
Package double_package() {
  Package p;
  RandomExpressions random(20240611);
  for (int k = 0; k < 4; ++k) p.functions.push_back(random.make(cat({"random", num(k)}), 120));
  p.functions.push_back(arm_function("arm"));
  p.functions.push_back(rmpc::testing::single_shooting_rollout(4));
  p.functions.push_back(multiple_shooting_function("shooting", 3));
  for (auto& f : corner_functions()) p.functions.push_back(f);
  p.gen = std::make_unique<CodeGenerator>(
      "pkg", CodeGenOptions{"rmpc_", CodeGenOptions::Real::kDouble, {"test package"}});
  for (const auto& f : p.functions) p.gen->add(f);
  return p;
}

Package float_package() {
  Package p;
  p.functions.push_back(arm_function("arm"));
  p.functions.push_back(rmpc::testing::single_shooting_rollout(4));
  p.functions.push_back(multiple_shooting_function("shooting", 3));
  for (auto& f : corner_functions()) p.functions.push_back(f);
  p.gen = std::make_unique<CodeGenerator>("pkg_float",
                                          CodeGenOptions{"flt_", CodeGenOptions::Real::kFloat, {}});
  for (const auto& f : p.functions) p.gen->add(f);
  return p;
}

// A C file that exposes the header's macros as functions and allocates the work array from
// SZ_W (a constant expression, or -Wvla fails the build).
std::string macro_probe(const Package& p, const std::string& prefix) {
  std::ostringstream s;
  s << "#include \"" << p.gen->basename() << ".h\"\n\n";
  for (const Function& f : p.functions) {
    const std::string c = prefix + f.name();
    std::string m = c;
    for (char& ch : m) ch = static_cast<char>(std::toupper(static_cast<unsigned char>(ch)));
    s << "int probe_" << c << "(int* out);\n";
    s << "int probe_" << c << "(int* out) {\n  int k = 0;\n";
    s << "  out[k++] = " << m << "_SZ_W;\n  out[k++] = " << m << "_N_IN;\n  out[k++] = " << m
      << "_N_OUT;\n";
    for (int i = 0; i < f.n_in(); ++i) s << "  out[k++] = " << m << "_NNZ_IN_" << i << ";\n";
    for (int j = 0; j < f.n_out(); ++j) s << "  out[k++] = " << m << "_NNZ_OUT_" << j << ";\n";
    s << "  return k;\n}\n";
    // A call with statically sized work and buffers.
    s << "int call_" << c << "(const " << prefix << "real_t** arg, " << prefix
      << "real_t** res);\n";
    s << "int call_" << c << "(const " << prefix << "real_t** arg, " << prefix
      << "real_t** res) {\n  " << prefix << "real_t w[" << m << "_SZ_W];\n  return " << c
      << "(arg, res, w);\n}\n\n";
  }
  return s.str();
}

struct Compiled {
  Package package;
  std::vector<Library> libraries;
};

const Compiled& compiled_double() {
  static const Compiled c = [] {
    Compiled r{double_package(), {}};
    r.libraries =
        build_libraries("double", *r.package.gen, {{"probe.c", macro_probe(r.package, "rmpc_")}});
    return r;
  }();
  return c;
}

const Compiled& compiled_float() {
  static const Compiled c = [] {
    Compiled r{float_package(), {}};
    r.libraries =
        build_libraries("float", *r.package.gen, {{"probe.c", macro_probe(r.package, "flt_")}});
    return r;
  }();
  return c;
}

const Function& find(const Package& p, const std::string& name) {
  for (const auto& f : p.functions)
    if (f.name() == name) return f;
  throw std::out_of_range(name);
}

}  // namespace

// ---------------------------------------------------------------------------------------------

TEST_CASE("C compilers") {
  for (const auto& [name, path] :
       {std::pair<const char*, const char*>{"gcc", RMPC_TEST_GCC}, {"clang", RMPC_TEST_CLANG}})
    if (std::string(path).empty() || !fs::exists(path))
      WARN(name << " was not found at configure time: the generated C is not compiled with it");
  if (compilers().empty()) WARN("no C compiler: the emitted C is not compiled at all");
  for (const auto& c : compilers()) INFO(c.name << ": " << c.path);
  SUCCEED();
}

TEST_CASE("the random expressions use every operation of the op table") {
  const Package p = double_package();
  std::set<Op> used;
  for (const auto& f : p.functions)
    if (f.name().rfind("random", 0) == 0)
      for (const auto& ins : f.algorithm().instructions)
        if (ins.kind == rmpc::codegen::Instruction::Kind::kCompute) used.insert(ins.op);
  for (const auto& oi : rmpc::codegen::kOpTable) {
    INFO("operation " << oi.name);
    if (oi.arity > 0) CHECK(used.count(oi.op) == 1);
  }
}

TEST_CASE("emitted C compiles warning-free with gcc and clang and matches the interpreter") {
  const Compiled& c = compiled_double();
  for (const Library& lib : c.libraries) {
    require_compiled(lib);
    INFO("compiler: " << lib.compiler);
    std::mt19937 rng(7);
    SECTION(cat({"random expressions over every operation, ", lib.compiler})) {
      for (const Function& f : c.package.functions)
        if (f.name().rfind("random", 0) == 0)
          check_function<double>(f, *lib.so, cat({"rmpc_", f.name()}), rng, 25, -2, 2, 1e-12,
                                 false);
    }
    SECTION(
        cat({"arm kinematics with gradient, Jacobian and Lagrangian Hessian, ", lib.compiler})) {
      check_function<double>(find(c.package, "arm"), *lib.so, "rmpc_arm", rng, 25, -2, 2, 1e-12,
                             false);
    }
    SECTION(cat({"single- and multiple-shooting rollouts, ", lib.compiler})) {
      check_function<double>(find(c.package, "rollout"), *lib.so, "rmpc_rollout", rng, 10, -1, 1,
                             1e-12, true);
      check_function<double>(find(c.package, "shooting"), *lib.so, "rmpc_shooting", rng, 10, -1, 1,
                             1e-12, true);
    }
    SECTION(cat({"corner cases of the calling convention, ", lib.compiler})) {
      for (const char* name : {"copy", "constant", "nothing", "empty_out"})
        check_function<double>(find(c.package, name), *lib.so, cat({"rmpc_", name}), rng, 2, -1, 1,
                               1e-12, false);
    }
    SECTION(cat({"work array sized by the SZ_W macro, ", lib.compiler})) {
      const Function& f = find(c.package, "shooting");
      auto* call = lib.so->get<int(const double**, double**)>("call_rmpc_shooting");
      const auto args = random_args<double>(f, rng, -1, 1);
      std::vector<const double*> arg;
      arg.reserve(args.size());
      for (const auto& a : args) arg.push_back(a.data());
      std::vector<std::vector<double>> out;
      std::vector<double*> res;
      out.reserve(static_cast<std::size_t>(f.n_out()));
      res.reserve(static_cast<std::size_t>(f.n_out()));
      for (int j = 0; j < f.n_out(); ++j) out.emplace_back(static_cast<std::size_t>(f.nnz_out(j)));
      for (auto& o : out) res.push_back(o.data());
      REQUIRE(call(arg.data(), res.data()) == 0);
      CHECK(compare(out, f(args), 1e-12, true).output < 0);
    }
  }
}

TEST_CASE("the interpreter agrees with the double-precision model and with finite differences") {
  // Guards against comparing two equally wrong things: the arm Function itself is right.
  const Function f = arm_function("arm");
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> u(-1.5, 1.5);
  for (int t = 0; t < 5; ++t) {
    rmpc::model::Joints<double> q;
    for (int i = 0; i < 4; ++i) q[i] = u(rng);
    std::vector<double> target{u(rng), u(rng), u(rng)}, lambda{u(rng), u(rng), u(rng)};
    const double sigma = 0.7;
    auto eval = [&](const rmpc::model::Joints<double>& x) {
      return f({{x[0], x[1], x[2], x[3]}, target, {sigma}, lambda});
    };
    const auto out = eval(q);
    const auto p = rmpc::model::end_effector<double>(arm(), q);
    for (int i = 0; i < 3; ++i)
      CHECK(out[0][static_cast<std::size_t>(i)] == Approx(p[i]).epsilon(1e-12));
    // Gradient of the Lagrangian, sigma grad f + jac_p' lambda, by central differences.
    auto grad_l = [&](const std::vector<std::vector<double>>& o) {
      std::vector<double> g(4);
      const Sparsity& sp = f.sparsity_out(3);
      for (int c = 0; c < 4; ++c) {
        g[static_cast<std::size_t>(c)] = sigma * o[2][static_cast<std::size_t>(c)];
        for (int k = sp.colind()[static_cast<std::size_t>(c)];
             k < sp.colind()[static_cast<std::size_t>(c) + 1]; ++k)
          g[static_cast<std::size_t>(c)] +=
              o[3][static_cast<std::size_t>(k)] *
              lambda[static_cast<std::size_t>(sp.row()[static_cast<std::size_t>(k)])];
      }
      return g;
    };
    const double h = 1e-6;
    for (int c = 0; c < 4; ++c) {
      auto qp = q, qm = q;
      qp[c] += h;
      qm[c] -= h;
      const auto op = eval(qp), om = eval(qm);
      CHECK(out[2][static_cast<std::size_t>(c)] ==
            Approx((op[1][0] - om[1][0]) / (2 * h)).epsilon(1e-6).margin(1e-8));
      const auto gp = grad_l(op), gm = grad_l(om);
      for (int r = c; r < 4; ++r) {
        const int k = f.sparsity_out(4).find(r, c);
        const double fd =
            (gp[static_cast<std::size_t>(r)] - gm[static_cast<std::size_t>(r)]) / (2 * h);
        const double hrc = k < 0 ? 0.0 : out[4][static_cast<std::size_t>(k)];
        CHECK(hrc == Approx(fd).epsilon(1e-5).margin(1e-7));
      }
    }
  }
}

TEST_CASE("single precision compiles warning-free (-Wdouble-promotion) and matches to 1e-5") {
  const Compiled& c = compiled_float();
  CHECK(c.package.gen->header().find("typedef float flt_real_t;") != std::string::npos);
  for (const Library& lib : c.libraries) {
    require_compiled(lib);
    INFO("compiler: " << lib.compiler);
    std::mt19937 rng(11);
    check_function<float>(find(c.package, "arm"), *lib.so, "flt_arm", rng, 20, -2, 2, 1e-5, true);
    check_function<float>(find(c.package, "rollout"), *lib.so, "flt_rollout", rng, 10, -1, 1, 1e-5,
                          true);
    check_function<float>(find(c.package, "shooting"), *lib.so, "flt_shooting", rng, 10, -1, 1,
                          1e-5, true);
    for (const char* name : {"copy", "constant", "nothing", "empty_out"})
      check_function<float>(find(c.package, name), *lib.so, cat({"flt_", name}), rng, 2, -1, 1,
                            1e-5, true);
  }
}

TEST_CASE("the header's macros and the query functions describe the Function") {
  for (const Compiled* c : {&compiled_double(), &compiled_float()}) {
    const std::string prefix = c == &compiled_double() ? "rmpc_" : "flt_";
    for (const Library& lib : c->libraries) {
      require_compiled(lib);
      for (const Function& f : c->package.functions) {
        const std::string n = prefix + f.name();
        INFO("compiler " << lib.compiler << ", function " << n);
        // An emitted function keeps its slots in locals and needs no work array; SZ_W is still
        // 1, since C has no arrays of length zero.
        const int sz_w = 1;
        std::vector<int> expected{sz_w, f.n_in(), f.n_out()};
        for (int i = 0; i < f.n_in(); ++i) expected.push_back(f.nnz_in(i));
        for (int j = 0; j < f.n_out(); ++j) expected.push_back(f.nnz_out(j));
        std::vector<int> macros(expected.size() + 1, -1);
        const int count = lib.so->get<int(int*)>(cat({"probe_", n}))(macros.data());
        macros.resize(static_cast<std::size_t>(count));
        CHECK(macros == expected);

        CHECK(lib.so->get<IntQuery>(cat({n, "_work_size"}))() == sz_w);
        CHECK(lib.so->get<IntQuery>(cat({n, "_n_in"}))() == f.n_in());
        CHECK(lib.so->get<IntQuery>(cat({n, "_n_out"}))() == f.n_out());
        auto* name_in = lib.so->get<NameQuery>(cat({n, "_name_in"}));
        auto* name_out = lib.so->get<NameQuery>(cat({n, "_name_out"}));
        auto* sp_in = lib.so->get<SparsityQuery>(cat({n, "_sparsity_in"}));
        auto* sp_out = lib.so->get<SparsityQuery>(cat({n, "_sparsity_out"}));
        auto layout = [](const int* p) {
          // rows, cols, colind[cols + 1], row[nnz]
          const int cols = p[1], nnz = p[2 + cols];
          return std::vector<int>(p, p + 2 + cols + 1 + nnz);
        };
        for (int i = 0; i < f.n_in(); ++i) {
          REQUIRE(name_in(i) != nullptr);
          CHECK(std::string(name_in(i)) == f.name_in(i));
          REQUIRE(sp_in(i) != nullptr);
          CHECK(layout(sp_in(i)) == f.sparsity_in(i).compressed());
        }
        for (int j = 0; j < f.n_out(); ++j) {
          REQUIRE(name_out(j) != nullptr);
          CHECK(std::string(name_out(j)) == f.name_out(j));
          REQUIRE(sp_out(j) != nullptr);
          CHECK(layout(sp_out(j)) == f.sparsity_out(j).compressed());
        }
        CHECK(name_in(-1) == nullptr);
        CHECK(name_in(f.n_in()) == nullptr);
        CHECK(name_out(f.n_out()) == nullptr);
        CHECK(sp_in(f.n_in()) == nullptr);
        CHECK(sp_out(-1) == nullptr);
      }
    }
  }
}

TEST_CASE("null result pointers skip outputs") {
  const Compiled& c = compiled_double();
  const Function& f = find(c.package, "shooting");
  std::mt19937 rng(5);
  const auto args = random_args<double>(f, rng, -1, 1);
  const auto ref = f(args);
  for (const Library& lib : c.libraries) {
    require_compiled(lib);
    auto* cf = lib.so->get<CFunction<double>>("rmpc_shooting");
    for (int only = -1; only < f.n_out(); ++only) {
      INFO("compiler " << lib.compiler << ", only output " << only);
      std::vector<bool> want(static_cast<std::size_t>(f.n_out()), false);
      if (only >= 0) want[static_cast<std::size_t>(only)] = true;
      const auto r = call_c<double>(f, cf, args, want);
      REQUIRE(r.rc == 0);
      CHECK_FALSE(r.overran);  // also: the skipped outputs were not written
      if (only >= 0)
        CHECK(compare({r.out[static_cast<std::size_t>(only)]},
                      {ref[static_cast<std::size_t>(only)]}, 1e-12, true)
                  .output < 0);
    }
    // Every other output.
    std::vector<bool> want(static_cast<std::size_t>(f.n_out()));
    for (std::size_t j = 0; j < want.size(); ++j) want[j] = j % 2 == 1;
    const auto r = call_c<double>(f, cf, args, want);
    CHECK_FALSE(r.overran);
    for (std::size_t j = 1; j < want.size(); j += 2)
      CHECK(compare({r.out[j]}, {ref[j]}, 1e-12, true).output < 0);
  }
  // The interpreter follows the same convention.
  std::vector<const double*> arg;
  arg.reserve(args.size());
  for (const auto& a : args) arg.push_back(a.data());
  std::vector<double> g(ref[1].size(), kGuard);
  std::vector<double*> res(static_cast<std::size_t>(f.n_out()), nullptr);
  res[1] = g.data();
  std::vector<double> w(static_cast<std::size_t>(f.work_size()));
  f.eval(arg.data(), res.data(), w.data());
  CHECK(g == ref[1]);
}

TEST_CASE("two packages with different prefixes link into one shared object") {
  const Expr x = Expr::symbol("x"), y = Expr::symbol("y");
  // Same file layout, same function names, different precision and sparsity patterns.
  const Function fa("f", {{"x", {x}}, {"y", {y}}}, {{"out", std::vector<Expr>{x * y, x - y}}});
  const Function fb("f", {{"x", {x}}}, {{"out", exp(x)}});
  CodeGenerator a("pkg_a", CodeGenOptions{"pa_", CodeGenOptions::Real::kDouble, {}});
  CodeGenerator b("pkg_b", CodeGenOptions{"pb_", CodeGenOptions::Real::kFloat, {}});
  const Function arm_a = arm_function("arm"), arm_b = arm_function("arm");
  a.add(fa);
  a.add(arm_a);
  b.add(fb);
  b.add(arm_b);
  const fs::path dir = subdir("two_packages");
  a.write(dir);
  b.write(dir);
  // One translation unit sees both headers (distinct real_t typedefs and guards); another one
  // includes both sources (distinct static sparsity arrays).
  write_text(dir / "both.c",
             "#include \"pkg_a.h\"\n#include \"pkg_b.h\"\n\n"
             "double both(double v);\n"
             "double both(double v) {\n"
             "  pa_real_t ia[2] = {v, 2.0}, oa[2], wa[PA_F_SZ_W];\n"
             "  pb_real_t ib[1] = {(pb_real_t)v}, ob[1], wb[PB_F_SZ_W];\n"
             "  const pa_real_t* arga[2] = {ia, ia + 1};\n"
             "  pa_real_t* resa[1] = {oa};\n"
             "  const pb_real_t* argb[1] = {ib};\n"
             "  pb_real_t* resb[1] = {ob};\n"
             "  pa_f(arga, resa, wa);\n"
             "  pb_f(argb, resb, wb);\n"
             "  return oa[0] + (double)ob[0];\n"
             "}\n");
  write_text(dir / "unity.c", "#include \"pkg_a.c\"\n#include \"pkg_b.c\"\n");
  for (const Compiler& cc : compilers()) {
    INFO("compiler " << cc.name);
    const auto split =
        compile(cc, dir, {"pkg_a.c", "pkg_b.c", "both.c"}, cat({"split_", cc.name, ".so"}));
    INFO(split.command << "\n" << split.log);
    REQUIRE(split.ok);
    const auto unity = compile(cc, dir, {"unity.c"}, cat({"unity_", cc.name, ".so"}));
    INFO(unity.command << "\n" << unity.log);
    REQUIRE(unity.ok);
    for (const char* so_name : {"split_", "unity_"}) {
      SharedObject so(dir / cat({so_name, cc.name, ".so"}));
      std::mt19937 rng(1);
      check_function<double>(fa, so, "pa_f", rng, 3, -1, 1, 1e-12, false);
      check_function<float>(fb, so, "pb_f", rng, 3, -1, 1, 1e-6, true);
      check_function<double>(arm_a, so, "pa_arm", rng, 3, -1, 1, 1e-12, false);
      check_function<float>(arm_b, so, "pb_arm", rng, 3, -1, 1, 1e-5, true);
      if (std::string(so_name) == "split_") {
        auto* both = so.get<double(double)>("both");
        CHECK(both(0.5) == Approx(0.5 * 2.0 + std::exp(0.5)).epsilon(1e-6));
      }
    }
  }
}

TEST_CASE("the sine and cosine of one operand are one call, within 2 ulps of <math.h>") {
  const Expr x = Expr::symbol("x");
  const Function f("trig", {{"x", {x}}}, {{"s", sin(x)}, {"c", cos(x)}});
  CodeGenerator gen("trig", CodeGenOptions{"tr_", CodeGenOptions::Real::kDouble, {}});
  gen.add(f);
  const std::string src = gen.source();
  CHECK(src.find("  tr_sin_cos(a0[0], &t") != std::string::npos);
  CHECK(src.find("= sin(a0") == std::string::npos);
  CHECK(src.find("= cos(a0") == std::string::npos);
  // Single precision calls <math.h> (a compiler may still merge the two into sincosf).
  CodeGenerator single("trig", CodeGenOptions{"tr_", CodeGenOptions::Real::kFloat, {}});
  single.add(f);
  CHECK(single.source().find("sin_cos") == std::string::npos);
  CHECK(single.source().find("sinf(a0[0])") != std::string::npos);
  // Without a pair there is no such function (it would be unused).
  CodeGenerator lone("trig", CodeGenOptions{"tr_", CodeGenOptions::Real::kDouble, {}});
  lone.add(Function("s", {{"x", {x}}}, {{"s", sin(x)}}));
  CHECK(lone.source().find("sin_cos") == std::string::npos);

  // Arguments: a fine grid through the fast range and past its end (|x| < 256 and beyond), the
  // doubles nearest to multiples of pi/2 (where the reduction cancels) and their neighbours,
  // tiny and subnormal values, signed zeros, infinities and NaN.
  std::vector<double> xs;
  for (int i = -300000; i <= 300000; ++i) xs.push_back(i * 1e-3);
  for (int k = -170; k <= 170; ++k) {
    double lo = k * 1.5707963267948966, hi = lo;
    for (int j = 0; j < 20; ++j) {
      xs.push_back(lo);
      xs.push_back(hi);
      lo = std::nextafter(lo, -HUGE_VAL);
      hi = std::nextafter(hi, HUGE_VAL);
    }
  }
  for (int e = -1074; e <= 8; ++e)
    for (double m : {1.0, -1.0, 1.7, -1.3}) xs.push_back(std::ldexp(m, e));
  for (double v : {0.0, -0.0, 255.99999999999997, 256.0, -256.0, 1e22, HUGE_VAL, -HUGE_VAL,
                   std::numeric_limits<double>::quiet_NaN()})
    xs.push_back(v);

  auto ulps = [](double got, double want) {
    if (got == want) return 0.0;
    const double a = std::abs(want);
    return std::abs(got - want) / (std::nextafter(a, HUGE_VAL) - a);
  };
  const std::vector<Library> libs = build_libraries("trig", gen, {});
  for (const Library& lib : libs) {
    require_compiled(lib);
    INFO("compiler: " << lib.compiler);
    auto* cf = lib.so->get<CFunction<double>>("tr_trig");
    double worst_s = 0, worst_c = 0;
    int wrong_special = 0;
    for (double v : xs) {
      double s = 0, c = 0;
      const double* arg[1] = {&v};
      double* res[2] = {&s, &c};
      REQUIRE(cf(arg, res, nullptr) == 0);
      const double ws = std::sin(v), wc = std::cos(v);
      if (!std::isfinite(v) || v == 0) {
        wrong_special += !(std::isnan(ws) ? std::isnan(s) : s == ws) ||
                         std::signbit(s) != std::signbit(ws) ||
                         !(std::isnan(wc) ? std::isnan(c) : c == wc);
        continue;
      }
      worst_s = std::max(worst_s, ulps(s, ws));
      worst_c = std::max(worst_c, ulps(c, wc));
    }
    CHECK(wrong_special == 0);
    CHECK(worst_s <= 2.0);
    CHECK(worst_c <= 2.0);
  }
}

TEST_CASE("emission is deterministic") {
  // The same generator twice, and the whole package rebuilt from scratch.
  const Package p = double_package();
  CHECK(p.gen->header() == p.gen->header());
  CHECK(p.gen->source() == p.gen->source());
  const Package q = double_package();
  CHECK(p.gen->header() == q.gen->header());
  CHECK(p.gen->source() == q.gen->source());
  CodeGenerator copy = *p.gen;
  CHECK(copy.source() == p.gen->source());
}

TEST_CASE("golden: the full text for f(x, y) = sin(x) * y + 2") {
  const Expr x = Expr::symbol("x"), y = Expr::symbol("y");
  const Function f("f", {{"x", {x}}, {"y", {y}}}, {{"out", sin(x) * y + 2}});
  CodeGenerator gen("golden", CodeGenOptions{"g_", CodeGenOptions::Real::kDouble, {"a note"}});
  gen.add(f);
  const std::string header = R"(/* golden.h: generated by the rmpc code generator. Do not edit.
 * a note
 */
#ifndef G_GOLDEN_H
#define G_GOLDEN_H

#ifdef __cplusplus
extern "C" {
#endif

typedef double g_real_t;

/* g_f: x[1], y[1] -> out[1x1, nnz 1] */
#define G_F_SZ_W 1
#define G_F_N_IN 2
#define G_F_N_OUT 1
#define G_F_NNZ_IN_0 1
#define G_F_NNZ_IN_1 1
#define G_F_NNZ_OUT_0 1
int g_f(const g_real_t** arg, g_real_t** res, g_real_t* w);
int g_f_work_size(void);
int g_f_n_in(void);
int g_f_n_out(void);
const char* g_f_name_in(int i);
const char* g_f_name_out(int i);
const int* g_f_sparsity_in(int i);
const int* g_f_sparsity_out(int i);

#ifdef __cplusplus
}
#endif

#endif /* G_GOLDEN_H */
)";
  const std::string source = R"(/* golden.c: generated by the rmpc code generator. Do not edit.
 * a note
 */
#include "golden.h"

#include <math.h>

static const int g_sp0[] = {1, 1, 0, 1, 0};

int g_f(const g_real_t** arg, g_real_t** res, g_real_t* w) {
  const g_real_t* a0 = arg[0];
  const g_real_t* a1 = arg[1];
  g_real_t* r0 = res[0];
  (void)w;
  g_real_t t0;
  t0 = sin(a0[0]);
  t0 = t0 * a1[0];
  t0 = t0 + 2.0;
  if (r0) r0[0] = t0;
  return 0;
}

int g_f_work_size(void) { return G_F_SZ_W; }
int g_f_n_in(void) { return G_F_N_IN; }
int g_f_n_out(void) { return G_F_N_OUT; }
const char* g_f_name_in(int i) {
  switch (i) {
    case 0: return "x";
    case 1: return "y";
    default: return 0;
  }
}
const char* g_f_name_out(int i) {
  switch (i) {
    case 0: return "out";
    default: return 0;
  }
}
const int* g_f_sparsity_in(int i) {
  switch (i) {
    case 0: return g_sp0;
    case 1: return g_sp0;
    default: return 0;
  }
}
const int* g_f_sparsity_out(int i) {
  switch (i) {
    case 0: return g_sp0;
    default: return 0;
  }
}

)";
  CHECK(gen.header() == header);
  CHECK(gen.source() == source);
}

TEST_CASE("the emitted source allocates nothing, has no mutable globals, includes only <math.h>") {
  const Package p = double_package();
  const std::string src = p.gen->source(), hdr = p.gen->header();
  for (const char* word : {"malloc", "calloc", "realloc", "free(", "alloca", "stdlib", "stdio"}) {
    INFO(word);
    CHECK(src.find(word) == std::string::npos);
    CHECK(hdr.find(word) == std::string::npos);
  }
  std::istringstream lines(src);
  std::vector<std::string> includes;
  int statics = 0;
  for (std::string line; std::getline(lines, line);) {
    INFO(line);
    if (line.rfind("#include", 0) == 0) includes.push_back(line);
    for (std::size_t at = line.find("static"); at != std::string::npos;
         at = line.find("static", at + 1)) {
      ++statics;
      // Const data, or the package's sine and cosine function (which keeps no state).
      CHECK((line.compare(at, 13, "static const ") == 0 ||
             line.rfind("static void rmpc_sin_cos(double x, double* s, double* c) {", 0) == 0));
    }
    // A file-scope declaration (not a function) must be const data.
    if (!line.empty() && line[0] != ' ' && line[0] != '#' && line[0] != '/' && line[0] != '}' &&
        line.back() == ';')
      CHECK((line.rfind("static const ", 0) == 0 || line.rfind("const ", 0) == 0));
  }
  CHECK(statics > 0);
  CHECK(includes == std::vector<std::string>{"#include \"pkg.h\"", "#include <math.h>"});
  CHECK(hdr.find("#include") == std::string::npos);
}

TEST_CASE("invalid names throw std::invalid_argument") {
  const CodeGenOptions ok{"p_", CodeGenOptions::Real::kDouble, {}};
  for (const char* bad : {"", "1pkg", "pkg-1", "pkg.c", "my pkg", "pk\xc3\xa9"}) {
    INFO("basename '" << bad << "'");
    CHECK_THROWS_AS(CodeGenerator(bad, ok), std::invalid_argument);
  }
  for (const char* bad : {"1", "a-", "a b", "\xc3\xa9_", "__", "_X"}) {
    INFO("prefix '" << bad << "'");
    CHECK_THROWS_AS(CodeGenerator("pkg", CodeGenOptions{bad, CodeGenOptions::Real::kDouble, {}}),
                    std::invalid_argument);
  }
  CHECK_NOTHROW(CodeGenerator("pkg", CodeGenOptions{"", CodeGenOptions::Real::kDouble, {}}));
  CHECK_NOTHROW(CodeGenerator("_pkg", CodeGenOptions{"_p", CodeGenOptions::Real::kDouble, {}}));

  const Expr a = Expr::symbol("a");
  auto fn = [&](const std::string& name) { return Function(name, {{"a", {a}}}, {{"o", sin(a)}}); };
  CodeGenerator gen("pkg", ok);
  for (const char* bad : {"", "2f", "f-g", "f g", "f.g", "f\xc3\xa9"}) {
    INFO("function '" << bad << "'");
    CHECK_THROWS_AS(gen.add(fn(bad)), std::invalid_argument);
  }
  gen.add(fn("f"));
  CHECK_THROWS_AS(gen.add(fn("f")), std::invalid_argument);        // twice
  CHECK_THROWS_AS(gen.add(fn("F")), std::invalid_argument);        // P_F_SZ_W twice
  CHECK_THROWS_AS(gen.add(fn("f_n_in")), std::invalid_argument);   // a query of f
  CHECK_THROWS_AS(gen.add(fn("real_t")), std::invalid_argument);   // p_real_t
  CHECK_THROWS_AS(gen.add(fn("sp0")), std::invalid_argument);      // p_sp0, a sparsity array
  CHECK_THROWS_AS(gen.add(fn("sin_cos")), std::invalid_argument);  // the package's p_sin_cos
  CHECK_THROWS_AS(gen.add_array("sin_cos", std::vector<int>{1}), std::invalid_argument);
  CHECK_NOTHROW(gen.add(fn("g")));
  CHECK_NOTHROW(gen.add(fn("sin")));  // p_sin is fine with a prefix...
  CodeGenerator bare("pkg", CodeGenOptions{"", CodeGenOptions::Real::kDouble, {}});
  CHECK_THROWS_AS(bare.add(fn("sin")), std::invalid_argument);  // ...but clashes with <math.h>
  CHECK_THROWS_AS(bare.add(fn("sqrtf")), std::invalid_argument);
  CHECK_THROWS_AS(bare.add(fn("NAN")), std::invalid_argument);
  CHECK_THROWS_AS(bare.add(fn("double")), std::invalid_argument);
  CHECK_THROWS_AS(bare.add(fn("int")), std::invalid_argument);
  CHECK_NOTHROW(bare.add(fn("f")));
  CHECK_THROWS_AS(bare.add(fn("F_SZ_W")), std::invalid_argument);  // hidden by the macro of f
  CHECK_THROWS_AS(bare.add(fn("F_NNZ_OUT_0")), std::invalid_argument);
  CHECK_THROWS_AS(bare.add(fn("PKG_H")), std::invalid_argument);  // the include guard
  CHECK_NOTHROW(bare.add(fn("arm_f")));
}

TEST_CASE("indexed defines are function-like macros; no two data define the same macro") {
  CodeGenerator gen("pkg", CodeGenOptions{"p_", CodeGenOptions::Real::kDouble, {}});
  gen.add_indexed_define("w_u", 0, 12, "u_k (rad/s)");
  gen.add_indexed_define("p_z", 5, 1);
  gen.add_define("w_u_size", 4);
  const std::string h = gen.header();
  CHECK_THAT(h, Catch::Contains("/* u_k (rad/s) */\n#define P_W_U(k) (0 + 12 * (k))\n"));
  CHECK_THAT(h, Catch::Contains("#define P_P_Z(k) (5 + (k))\n"));
  CHECK_THAT(gen.source(), !Catch::Contains("w_u"));
  // The array x's size macro is X_SIZE: a define of that name would hide it, and the other way.
  gen.add_array("x", std::vector<int>{1, 2});
  CHECK_THROWS_WITH(gen.add_define("x_size", 2), Catch::Contains("'P_X_SIZE'"));
  CHECK_THROWS_WITH(gen.add_array("w_u", std::vector<int>{1}), Catch::Contains("added twice"));
  CHECK_NOTHROW(gen.add_array("w", std::vector<int>{1}));  // P_W_SIZE is free
  CHECK_THROWS_WITH(gen.add_indexed_define("W_U", 0, 1), Catch::Contains("added twice"));
}

TEST_CASE("free text cannot break out of comments and strings") {
  // Banner notes and input/output names are free text: "*/" must not end a comment, two
  // question marks must not start a trigraph, "/*" must not nest.
  const Expr a = Expr::symbol("a");
  const Function f("f", {{"in */ ?\?/ /*", {a}}}, {{"out \"?\?=\" \\ \n", cos(a)}});
  CodeGenerator gen(
      "text", CodeGenOptions{
                  "t_", CodeGenOptions::Real::kDouble, {"note */ int x; /* ?\?/", "second\nline"}});
  gen.add(f);
  CHECK(gen.source().find("?\?") == std::string::npos);
  CHECK(gen.header().find("?\?") == std::string::npos);
  for (const Compiler& cc : compilers()) {
    INFO("compiler " << cc.name);
    const fs::path dir = subdir("text");
    gen.write(dir);
    const auto r = compile(cc, dir, {"text.c"}, cat({"text_", cc.name, ".so"}), "-trigraphs");
    INFO(r.command << "\n" << r.log);
    REQUIRE(r.ok);
    SharedObject so(dir / cat({"text_", cc.name, ".so"}));
    CHECK(std::string(so.get<NameQuery>("t_f_name_in")(0)) == f.name_in(0));
    CHECK(std::string(so.get<NameQuery>("t_f_name_out")(0)) == f.name_out(0));
  }
}

TEST_CASE("constants: exact round trip, signed zero, infinities and NaN") {
  const Expr a = Expr::symbol("a");
  const double third = 1.0 / 3.0, tiny = 4.9406564584124654e-324, big = 1.7976931348623157e308;
  // Constants reach the C unfolded as operands of operations on the input.
  const std::vector<Expr> out{a * third,
                              a + tiny,
                              a * big,
                              Expr(-0.0),
                              a + (-1.5),
                              fmin(a, Expr(1.0) / 0.0),
                              fmax(a, -(Expr(1.0) / 0.0)),
                              a + sqrt(Expr(-1.0)),
                              a * 1e300};
  const Function f("k", {{"a", {a}}}, {{"out", out}});
  for (const auto real : {CodeGenOptions::Real::kDouble, CodeGenOptions::Real::kFloat}) {
    const bool single = real == CodeGenOptions::Real::kFloat;
    CodeGenerator gen(single ? "kf" : "kd", CodeGenOptions{"k_", real, {}});
    gen.add(f);
    const std::string src = gen.source();
    CHECK(src.find(single ? "INFINITY" : "HUGE_VAL") != std::string::npos);
    CHECK(src.find(single ? "NAN" : "((double)NAN)") != std::string::npos);
    if (single) CHECK(src.find("a0[0] * INFINITY") != std::string::npos);  // 1e300 overflows
    for (const Compiler& cc : compilers()) {
      INFO("compiler " << cc.name << (single ? ", float" : ", double"));
      const fs::path dir = subdir(cat({"constants_", single ? "float" : "double"}));
      gen.write(dir);
      const std::string so_name = cat({gen.basename(), "_", cc.name, ".so"});
      const auto r = compile(cc, dir, {cat({gen.basename(), ".c"})}, so_name);
      INFO(r.command << "\n" << r.log);
      REQUIRE(r.ok);
      SharedObject so(dir / so_name);
      const std::vector<std::vector<double>> args{{0.75}};
      const auto ref = f(args);
      if (!single) {
        const auto c = call_c<double>(f, so.get<CFunction<double>>("k_k"), args);
        REQUIRE(c.rc == 0);
        for (std::size_t k = 0; k < ref[0].size(); ++k) {
          INFO("element " << k);
          // Bit for bit, signed zero included.
          if (std::isnan(ref[0][k]))
            CHECK(std::isnan(c.out[0][k]));
          else
            CHECK(std::bit_cast<std::uint64_t>(c.out[0][k]) ==
                  std::bit_cast<std::uint64_t>(ref[0][k]));
        }
      } else {
        const auto c = call_c<float>(f, so.get<CFunction<float>>("k_k"), args);
        REQUIRE(c.rc == 0);
        CHECK(c.out[0][0] == Approx(ref[0][0]).epsilon(1e-6));
        CHECK(std::signbit(c.out[0][3]));
        CHECK(c.out[0][6] == 0.75);
        CHECK(std::isnan(c.out[0][7]));
        CHECK(std::isinf(c.out[0][8]));
      }
    }
  }
}

TEST_CASE("write() reports a directory it cannot create") {
  const fs::path blocker = subdir("blocked") / "file";
  write_text(blocker, "not a directory");
  CodeGenerator gen("pkg", CodeGenOptions{});
  CHECK_THROWS_AS(gen.write(blocker / "sub"), std::runtime_error);
}

TEST_CASE("write() that fails on the .c leaves the older pair as it was and no temporary") {
  const fs::path dir = subdir("half_written");
  const Expr x = Expr::symbol("x");
  CodeGenerator old_gen("pkg", CodeGenOptions{});
  old_gen.add(Function("f", {{"x", {x}}}, {{"y", std::vector<Expr>{x}}}));
  old_gen.write(dir);
  const std::string old_h = read_text(dir / "pkg.h");
  CodeGenerator gen("pkg", CodeGenOptions{});
  gen.add(Function("f", {{"x", {x}}}, {{"y", std::vector<Expr>{x * x, x}}}));
  REQUIRE(gen.header() != old_h);
  // A directory where the .c goes: the new header must not replace the old one either.
  fs::remove(dir / "pkg.c");
  fs::create_directories(dir / "pkg.c" / "inside");
  CHECK_THROWS_WITH(gen.write(dir), Catch::Matchers::Contains((dir / "pkg.c").string()));
  CHECK(read_text(dir / "pkg.h") == old_h);
  CHECK(fs::is_directory(dir / "pkg.c" / "inside"));
  CHECK(std::distance(fs::directory_iterator(dir), fs::directory_iterator()) == 2);
}
