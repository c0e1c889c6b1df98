#include "rmpc/io/output_files.h"

#include <fcntl.h>
#include <fmt/format.h>
#include <unistd.h>

#include <atomic>
#include <cerrno>
#include <cstdio>
#include <cstring>
#include <new>
#include <set>
#include <stdexcept>
#include <string>
#include <system_error>

namespace rmpc::io {
namespace {

// Unique within the process (across sets and threads), as the process id is across processes.
unsigned next_serial() {
  static std::atomic<unsigned> serial{0};
  return serial.fetch_add(1, std::memory_order_relaxed);
}

namespace fs = std::filesystem;

// A writer's message about the temporary, told about the file the user asked for.
std::string naming(std::string message, const fs::path& temporary, const fs::path& path) {
  const std::string from = temporary.string(), to = path.string();
  for (std::size_t at = message.find(from); at != std::string::npos;
       at = message.find(from, at + to.size()))
    message.replace(at, from.size(), to);
  if (message.find(to) == std::string::npos) message = fmt::format("{}: {}", to, message);
  return message;
}

void write_text(const fs::path& file, std::string_view text) {
  errno = 0;
  std::FILE* f = std::fopen(file.c_str(), "wb");
  if (f == nullptr)
    throw std::runtime_error(
        fmt::format("{}: cannot open for writing: {}", file.string(), std::strerror(errno)));
  const bool written = std::fwrite(text.data(), 1, text.size(), f) == text.size();
  const int err = errno;
  if (std::fclose(f) != 0 || !written)
    throw std::runtime_error(
        fmt::format("{}: cannot write: {}", file.string(), std::strerror(written ? errno : err)));
}

// The data of a written file on the disk before it is renamed into place, so that a crash
// cannot leave a renamed but empty file.
void flush_to_disk(const fs::path& temporary, const fs::path& path) {
  const int fd = ::open(temporary.c_str(), O_RDONLY | O_CLOEXEC);
  if (fd < 0)
    throw std::runtime_error(
        fmt::format("{}: cannot reopen what was written: {}", path.string(), std::strerror(errno)));
  const bool synced = ::fsync(fd) == 0 || errno == EINVAL;  // EINVAL: no fsync on this file system
  const int err = errno;
  ::close(fd);
  if (!synced)
    throw std::runtime_error(
        fmt::format("{}: cannot flush to the disk: {}", path.string(), std::strerror(err)));
}

// The renames themselves on the disk; a failure here loses nothing already in place.
void flush_directory(const fs::path& dir) {
  const int fd = ::open(dir.empty() ? "." : dir.c_str(), O_RDONLY | O_DIRECTORY | O_CLOEXEC);
  if (fd < 0) return;
  ::fsync(fd);
  ::close(fd);
}

}  // namespace

OutputFiles::~OutputFiles() {
  if (!committed_) discard();
}

void OutputFiles::create_directories(const fs::path& dir) {
  if (committed_) throw std::logic_error("OutputFiles: already committed");
  fs::path p = dir.has_filename() ? dir : dir.parent_path();
  std::vector<fs::path> missing;  // innermost first
  for (std::error_code ec; !p.empty() && !fs::exists(fs::symlink_status(p, ec));
       p = p.parent_path()) {
    missing.push_back(p);
    if (p == p.parent_path()) break;
  }
  created_dirs_.insert(created_dirs_.end(), missing.rbegin(), missing.rend());
  std::error_code ec;
  fs::create_directories(dir, ec);
  if (ec)
    throw std::runtime_error(
        fmt::format("{}: cannot create the directory: {}", dir.string(), ec.message()));
}

void OutputFiles::write(const fs::path& path, std::string_view text) {
  write_with(path, [text](const fs::path& temporary) { write_text(temporary, text); });
}

void OutputFiles::write_with(const fs::path& path, const Writer& write_to) {
  if (committed_) throw std::logic_error("OutputFiles: already committed");
  if (!path.has_filename())
    throw std::invalid_argument(fmt::format("{}: not a file name", path.string()));
  for (const Entry& e : entries_)
    if (e.path == path)
      throw std::invalid_argument(fmt::format("{}: written twice", path.string()));
  // Listed before it is written, so that a half-written temporary is removed too.
  entries_.push_back({path, temporary_beside(path, ".tmp"), {}});
  const fs::path& temporary = entries_.back().temporary;
  try {
    write_to(temporary);
    std::error_code ec;
    if (!fs::is_regular_file(temporary, ec))
      throw std::runtime_error(fmt::format("{}: was not written", path.string()));
  } catch (const std::bad_alloc&) {
    failed_ = true;
    throw;
  } catch (const std::exception& e) {
    failed_ = true;
    throw std::runtime_error(naming(e.what(), temporary, path));
  } catch (...) {
    failed_ = true;
    throw;
  }
}

void OutputFiles::commit() {
  if (committed_) throw std::logic_error("OutputFiles: already committed");
  if (failed_) throw std::logic_error("OutputFiles: a file failed to be written");
  try {
    for (const Entry& e : entries_) check_replaceable(e);
    for (const Entry& e : entries_) flush_to_disk(e.temporary, e.path);
    // The last rename needs no undo: when it fails, its file is still the old one.
    for (std::size_t i = 0; i + 1 < entries_.size(); ++i) back_up(entries_[i]);
    rename_all();
  } catch (...) {
    discard();
    throw;
  }
  committed_ = true;
  std::set<fs::path> dirs;
  for (const Entry& e : entries_) {
    std::error_code ec;
    if (!e.backup.empty()) fs::remove(e.backup, ec);
    dirs.insert(e.path.parent_path());
  }
  for (const fs::path& d : dirs) flush_directory(d);
}

fs::path OutputFiles::temporary_beside(const fs::path& path, std::string_view suffix) {
  // Hidden, and unique to this process and file, so that two commands writing the same output
  // at once each rename a whole file.
  return path.parent_path() /
         fmt::format(".{}.{}-{}{}", path.filename().string(), ::getpid(), next_serial(), suffix);
}

void OutputFiles::check_replaceable(const Entry& e) const {
  std::error_code ec;
  const fs::file_status s = fs::symlink_status(e.path, ec);
  if (fs::is_directory(s))
    throw std::runtime_error(
        fmt::format("{}: cannot write the file: a directory is in the way", e.path.string()));
  if (fs::exists(s) && !fs::is_regular_file(s) && !fs::is_symlink(s))
    throw std::runtime_error(fmt::format(
        "{}: cannot write the file: it exists and is not a regular file", e.path.string()));
}

void OutputFiles::back_up(Entry& e) {
  std::error_code ec;
  if (!fs::exists(fs::symlink_status(e.path, ec))) return;
  e.backup = temporary_beside(e.path, ".old");
  if (::link(e.path.c_str(), e.backup.c_str()) == 0) return;
  // A file system without hard links: a copy restores the content as well.
  if (fs::copy_file(e.path, e.backup, fs::copy_options::overwrite_existing, ec)) return;
  const fs::path backup = e.backup;
  e.backup.clear();
  fs::remove(backup, ec);
  throw std::runtime_error(fmt::format("{}: cannot keep the old file while it is replaced: {}",
                                       e.path.string(), ec.message()));
}

void OutputFiles::rename_all() {
  for (std::size_t i = 0; i < entries_.size(); ++i) {
    std::error_code ec;
    fs::rename(entries_[i].temporary, entries_[i].path, ec);
    if (!ec) continue;
    // Undo those already in place: the old file back, or no file where there was none.
    for (std::size_t j = 0; j < i; ++j) {
      Entry& done = entries_[j];
      std::error_code ignored;
      if (done.backup.empty())
        fs::remove(done.path, ignored);
      else {
        // Should this rename fail too, the old file survives under the backup's name.
        fs::rename(done.backup, done.path, ignored);
        done.backup.clear();
      }
    }
    throw std::runtime_error(
        fmt::format("{}: cannot write the file: {}", entries_[i].path.string(), ec.message()));
  }
}

void OutputFiles::discard() noexcept {
  std::error_code ec;
  for (const Entry& e : entries_) {
    fs::remove(e.temporary, ec);
    if (!e.backup.empty()) fs::remove(e.backup, ec);
  }
  // Innermost first; a directory that is not empty (someone else's files) stays.
  for (auto d = created_dirs_.rbegin(); d != created_dirs_.rend(); ++d) fs::remove(*d, ec);
}

}  // namespace rmpc::io
