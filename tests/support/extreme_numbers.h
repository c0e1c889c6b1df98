// for_each_extreme_number: every number of a valid file replaced, one at a time, by each of a set
// of extreme values (1e300, 5e-324, nan, inf, 2^63 - 1, ...), for tests that a loader reads or
// refuses each copy with its own error and nothing else. Returns how many copies were made.
#pragma once

#include <cstddef>
#include <regex>
#include <sstream>
#include <string>

#include "replace_line.h"

namespace rmpc::testing {

template <typename Visit>  // void(const std::string& text, int line, const std::string& mutated)
int for_each_extreme_number(const std::string& valid, Visit visit) {
  static const char* const kExtremes[] = {"1e300",
                                          "-1e300",
                                          "0",
                                          "-0.0",
                                          "5e-324",
                                          "-1",
                                          "1e6",
                                          "nan",
                                          "2147483648",
                                          "inf",
                                          "9223372036854775807"};
  const std::regex number(R"([0-9]+(\.[0-9]+)?(e-?[0-9]+)?)");
  std::istringstream in(valid);
  std::string line;
  int tried = 0;
  for (int i = 1; std::getline(in, line); ++i)
    for (auto m = std::sregex_iterator(line.begin(), line.end(), number);
         m != std::sregex_iterator(); ++m)
      for (const char* value : kExtremes) {
        const std::string mutated =
            line.substr(0, static_cast<std::size_t>(m->position())) + value +
            line.substr(static_cast<std::size_t>(m->position() + m->length()));
        visit(replace_line(valid, i, mutated), i, mutated);
        ++tried;
      }
  return tried;
}

}  // namespace rmpc::testing
