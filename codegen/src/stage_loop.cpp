#include <fmt/format.h>

#include <algorithm>
#include <map>
#include <stdexcept>

#include "stage_loop_source.h"
#include "stage_loop_template.h"

namespace rmpc::codegen {
namespace {

void check(const Function& signature, const Function& stage, const StageLoop& loop) {
  auto fail = [&](const std::string& why) {
    throw std::invalid_argument("CodeGenerator: loop '" + signature.name() + "' over '" +
                                stage.name() + "': " + why);
  };
  if (signature.n_out() != 1 || stage.n_out() != 1) fail("the loop and its stage need one output");
  if (loop.stages < 1) fail("needs a stage");
  int n_in = 0;
  for (int i = 0; i < stage.n_in(); ++i) n_in += stage.nnz_in(i);
  if (static_cast<int>(loop.gather.size()) != n_in)
    fail(fmt::format("{} gathered elements for {} stage inputs", loop.gather.size(), n_in));
  auto inside = [&](const StageLoop::Source& s, int k) {
    if (s.arg == StageLoop::kStageIndex) return true;
    if (s.arg < 0 || s.arg >= signature.n_in()) return false;
    const long at = s.offset + static_cast<long>(s.stride) * k;
    return at >= 0 && at < signature.nnz_in(s.arg);
  };
  for (std::size_t e = 0; e < loop.gather.size(); ++e) {
    const StageLoop::Element& el = loop.gather[e];
    if (!inside(el.first, 0) ||
        (loop.stages > 1 && (!inside(el.rest, 1) || !inside(el.rest, loop.stages - 1))))
      fail(fmt::format("stage input element {} is gathered from outside the inputs", e));
  }
  if (static_cast<int>(loop.scatter.size()) != loop.stages)
    fail(fmt::format("{} scatter rows for {} stages", loop.scatter.size(), loop.stages));
  for (const auto& row : loop.scatter) {
    if (static_cast<int>(row.size()) != stage.nnz_out(0))
      fail("a scatter row does not have one entry per nonzero of the stage output");
    for (int at : row)
      if (at < -1 || at >= signature.nnz_out(0)) fail("a scatter entry is outside the output");
  }
}

// How far interior stage 2's nonzeros are from stage 1's (0 below four stages, where no two
// interior stages follow each other).
int interior_step(const StageLoop& loop) {
  if (loop.stages < 4) return 0;
  for (std::size_t e = 0; e < loop.scatter[1].size(); ++e)
    if (loop.scatter[1][e] >= 0 && loop.scatter[2][e] >= 0)
      return loop.scatter[2][e] - loop.scatter[1][e];
  return 0;
}

// Pairs of a stage nonzero and its global nonzero less step k, per kind of stage (0 interior,
// 1 first, 2 last, 3 first and last). Throws when two stages of a kind differ.
std::map<int, std::vector<int>> scatter_tables(const Function& signature, const StageLoop& loop,
                                               int step) {
  const int n = loop.stages;
  std::map<int, std::vector<int>> tables;
  for (int k = 0; k < n; ++k) {
    const auto& row = loop.scatter[static_cast<std::size_t>(k)];
    std::vector<int> t;
    for (std::size_t e = 0; e < row.size(); ++e)
      if (row[e] >= 0) t.insert(t.end(), {static_cast<int>(e), row[e] - step * k});
    const int kind = (k == 0 ? 1 : 0) + (k == n - 1 ? 2 : 0);
    auto [it, added] = tables.emplace(kind, t);
    if (!added && it->second != t)
      throw std::invalid_argument(fmt::format(
          "CodeGenerator: loop '{}': the nonzeros of stage {} do not repeat those of the "
          "stages before it",
          signature.name(), k));
  }
  return tables;
}

}  // namespace

StageLoopSource stage_loop_source(const Function& signature, const Function& stage,
                                  int stage_work_size, const StageLoop& loop,
                                  const std::string& prefix, const std::string& real) {
  check(signature, stage, loop);
  const std::string fn = prefix + signature.name();
  const int step = interior_step(loop);
  const int n = loop.stages;

  const std::map<int, std::vector<int>> tables = scatter_tables(signature, loop, step);

  // Runs of elements whose sources are consecutive at every stage: (length, first.arg,
  // first.offset, rest.arg, rest.offset, rest.stride).
  std::vector<int> gather, starts;
  const StageLoop::Element* prev = nullptr;
  for (const StageLoop::Element& el : loop.gather) {
    const auto next = [](const StageLoop::Source& a, const StageLoop::Source& b) {
      return a.arg == b.arg && a.arg != StageLoop::kStageIndex && b.offset == a.offset + 1 &&
             a.stride == b.stride;
    };
    if (prev && next(prev->first, el.first) && next(prev->rest, el.rest))
      ++gather[gather.size() - 6];
    else
      gather.insert(gather.end(), {1, el.first.arg, el.first.offset, el.rest.arg, el.rest.offset,
                                   el.rest.stride});
    prev = &el;
  }
  int n_in = 0;
  for (int i = 0; i < stage.n_in(); ++i) {
    starts.push_back(n_in);
    n_in += stage.nnz_in(i);
  }
  std::string c = fmt::format(fmt::runtime(kStageLoopTable), fmt::arg("name", fn + "_gather"),
                              fmt::arg("values", fmt::join(gather, ", ")));
  c += fmt::format(fmt::runtime(kStageLoopTable), fmt::arg("name", fn + "_starts"),
                   fmt::arg("values", fmt::join(starts, ", ")));
  std::vector<std::string> scatter(4, "0");
  std::vector<int> scatter_n(4, 0);
  for (const auto& [kind, t] : tables) {
    if (t.empty()) continue;  // C has no empty arrays
    const std::string name = fmt::format("{}_scatter_{}", fn, kind);
    c += fmt::format(fmt::runtime(kStageLoopTable), fmt::arg("name", name),
                     fmt::arg("values", fmt::join(t, ", ")));
    scatter[static_cast<std::size_t>(kind)] = name;
    scatter_n[static_cast<std::size_t>(kind)] = static_cast<int>(t.size() / 2);
  }
  c += fmt::format(fmt::runtime(kStageLoopFunction), fmt::arg("fn", fn),
                   fmt::arg("stage", prefix + stage.name()), fmt::arg("real", real),
                   fmt::arg("n_in", n_in), fmt::arg("n_out", stage.nnz_out(0)),
                   fmt::arg("n_args", stage.n_in()), fmt::arg("n_runs", gather.size() / 6),
                   fmt::arg("nnz", signature.nnz_out(0)), fmt::arg("stages", n),
                   fmt::arg("last", n - 1), fmt::arg("step", step),
                   fmt::arg("scatter", fmt::join(scatter, ", ")),
                   fmt::arg("scatter_n", fmt::join(scatter_n, ", ")));
  return {c, n_in + stage.nnz_out(0) + std::max(stage_work_size, 1)};
}

}  // namespace rmpc::codegen
