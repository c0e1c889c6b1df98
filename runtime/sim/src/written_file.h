// WrittenFile: a file the run writers create or replace, opened and closed so that a failure to
// write it throws std::runtime_error naming it, never leaves it silently half-written.
#pragma once

#include <fmt/format.h>

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <memory>
#include <stdexcept>

namespace rmpc::sim {

using WrittenFile = std::unique_ptr<std::FILE, int (*)(std::FILE*)>;

inline WrittenFile open_for_writing(const std::filesystem::path& path) {
  errno = 0;
  WrittenFile f(std::fopen(path.c_str(), "wb"), &std::fclose);
  if (!f)
    throw std::runtime_error(
        fmt::format("{}: cannot open for writing: {}", path.string(), std::strerror(errno)));
  return f;
}

// Closes f; throws when a write or the close failed.
inline void close_written(WrittenFile f, const std::filesystem::path& path) {
  const bool failed = std::ferror(f.get()) != 0;
  if (std::fclose(f.release()) != 0 || failed)
    throw std::runtime_error(fmt::format("{}: cannot write the file", path.string()));
}

}  // namespace rmpc::sim
