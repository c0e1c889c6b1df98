// Mutated run files (written by rmpc simulate) through sim::read_run_csv, each written to a
// temporary file: each is refused with a std::runtime_error whose message starts with the
// file's path, or taken; a run it takes must be one a program could have written (values in
// their ranges, times strictly increasing, a known controller). Nothing else may escape.
#include <cstddef>
#include <cstdint>
#include <memory>
#include <set>
#include <sstream>
#include <stdexcept>
#include <string>
#include <string_view>

#include "fuzz_driver.h"
#include "plausibility_check.h"
#include "rmpc/sim/run_csv.h"
#include "scratch_directory.h"

namespace {

using rmpc::fuzz::Verdict;

// A message that names a column ("...: column u_beta: 'x' is not a number") must name one of
// the run file's columns (or its number): a reader that kept views of a line it has since
// overwritten prints garbage there.
void require_real_column(const std::string& message) {
  static const std::set<std::string, std::less<>> columns = [] {
    std::set<std::string, std::less<>> names;
    std::stringstream header(rmpc::sim::run_csv_header(0));
    for (std::string name; std::getline(header, name, ',');) names.insert(name);
    // The first line's keys, which its errors call columns too.
    for (const char* key : {"dt", "link_radius", "seed", "done", "cycles", "min_clearance",
                            "collisions", "struck_while_stopped", "unavoidable"})
      names.insert(key);
    return names;
  }();
  const auto object_column = [](std::string_view name) {  // obj<i>_x, _y, _h, _present
    if (!name.starts_with("obj")) return false;
    name.remove_prefix(3);
    const std::size_t digits = name.find_first_not_of("0123456789");
    if (digits == 0 || digits == name.npos) return false;
    name.remove_prefix(digits);
    return name == "_x" || name == "_y" || name == "_h" || name == "_present";
  };
  for (std::size_t at = message.find("column "); at != std::string::npos;
       at = message.find("column ", at + 1)) {
    const std::size_t begin = at + 7;
    const std::string_view name =
        std::string_view(message).substr(begin, message.find_first_of(": ", begin) - begin);
    const bool number = !name.empty() && name.find_first_not_of("0123456789") == name.npos;
    if (!number && !columns.contains(name) && !object_column(name))
      throw rmpc::fuzz::FuzzFailure("the error names a column that the file does not have\n  " +
                                    message);
  }
}

rmpc::fuzz::FuzzTarget make_target(const rmpc::fuzz::FuzzDriver& driver) {
  auto scratch = std::make_shared<rmpc::fuzz::ScratchDirectory>("run_csv");
  return {"run_csv", 15.0, driver.corpus_mutator(), [scratch](const std::string& text) {
            const std::filesystem::path file = scratch->path() / "fuzzed.csv";
            rmpc::fuzz::write_bytes(file, text);
            rmpc::sim::RunResult run;
            try {
              run = rmpc::sim::read_run_csv(file);
            } catch (const std::runtime_error& e) {
              rmpc::fuzz::require_located(e.what(), file.string());
              require_real_column(e.what());
              return Verdict::kRefused;
            }
            rmpc::fuzz::PlausibilityCheck::run(run);
            return Verdict::kAccepted;
          }};
}

}  // namespace

RMPC_FUZZ_ENTRY(make_target)
