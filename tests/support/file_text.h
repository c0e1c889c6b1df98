// file_text: a whole file's bytes as a string, for tests that start from an example file and
// change it, and write_file_text, its inverse. An unreadable or unwritable file is a test
// failure, not an empty text or a file left as it was.
#pragma once

#include <filesystem>
#include <fstream>
#include <iterator>
#include <stdexcept>
#include <string>

namespace rmpc_test {

inline std::string file_text(const std::filesystem::path& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw std::runtime_error("cannot read " + path.string());
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

// Replaces the file's bytes with text.
inline void write_file_text(const std::filesystem::path& path, const std::string& text) {
  std::ofstream out(path, std::ios::binary);
  if (!out || !(out << text).flush()) throw std::runtime_error("cannot write " + path.string());
}

}  // namespace rmpc_test
