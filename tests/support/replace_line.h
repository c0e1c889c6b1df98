// replace_line: a text with its line `line` (1-based) replaced by `replacement` (which may hold
// several lines, or none): how the config tests plant one error in a valid file.
#pragma once

#include <sstream>
#include <string>
#include <string_view>

namespace rmpc::testing {

inline std::string replace_line(std::string_view text, int line, std::string_view replacement) {
  std::string out;
  std::istringstream in{std::string(text)};
  std::string l;
  for (int i = 1; std::getline(in, l); ++i) {
    if (i != line) {
      out += l + "\n";
    } else if (!replacement.empty()) {
      out += std::string(replacement) + "\n";
    }
  }
  return out;
}

}  // namespace rmpc::testing
