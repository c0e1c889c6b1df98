// The fixed C of a StageLoop (CodeGenerator::add_loop), as fmt templates with named fields.
// kStageLoopTable is one file-scope table; kStageLoopFunction the loop, whose fields are:
//   fn      the loop's C name               stage   the stage function's C name
//   real    the package's real type          n_in    elements of the stage function's inputs
//   n_out   nonzeros of its output           n_args  its inputs
//   nnz     nonzeros of the global output    stages  the number of stages; last = stages - 1
//   n_runs  runs of <fn>_gather
//   step    how far the nonzeros of one interior stage are from the previous one's
// The tables <fn>_gather (per run of stage input elements read from consecutive elements: its
// length, the first stage's arg and offset, then arg, offset and stride; arg -1 is k), <fn>_starts
// (where each input starts) and <fn>_scatter[kind] (pairs of a stage nonzero and its global nonzero
// less step k, for kind 0 interior, 1 first, 2 last, 3 both) precede it.
#pragma once

namespace rmpc::codegen {

inline constexpr const char* kStageLoopTable = "static const int {name}[] = {{{values}}};\n";

inline constexpr const char* kStageLoopFunction =
    R"(static const int* const {fn}_scatter[4] = {{{scatter}}};
static const int {fn}_scatter_n[4] = {{{scatter_n}}};
int {fn}(const {real}** arg, {real}** res, {real}* w) {{
  {real}* in = w;
  {real}* out = w + {n_in};
  {real}* sw = w + {n_in} + {n_out};
  {real}* r = res[0];
  const {real}* sarg[{n_args}];
  {real}* sres[1];
  int k, e, i, j;
  if (!r) return 0;
  for (e = 0; e < {n_args}; ++e) sarg[e] = in + {fn}_starts[e];
  sres[0] = out;
  for (e = 0; e < {nnz}; ++e) r[e] = 0;
  for (k = 0; k < {stages}; ++k) {{
    const int kind = (k == 0) + 2 * (k == {last});
    const int* t = {fn}_scatter[kind];
    for (e = 0, i = 0; e < {n_runs}; ++e) {{
      const int* s = {fn}_gather + 6 * e;
      const int a = k == 0 ? s[1] : s[3];
      const int at = k == 0 ? s[2] : s[4] + s[5] * k;
      for (j = 0; j < s[0]; ++j, ++i) in[i] = a < 0 ? ({real})k : arg[a] ? arg[a][at + j] : ({real})0;
    }}
    if ({stage}(sarg, sres, sw)) return 1;
    for (e = 0; e < {fn}_scatter_n[kind]; ++e) r[{step} * k + t[2 * e + 1]] += out[t[2 * e]];
  }}
  return 0;
}}
)";

}  // namespace rmpc::codegen
