// OutputFiles: the files one command writes, made all or nothing. Each file is written to a
// temporary beside it (in its directory, so that the rename is atomic); commit() renames them all
// into place. Destroyed without commit(), or when commit() fails, it removes every temporary and
// the directories it created, and every file it was to write is left as it was: a command that
// fails leaves no new, changed or half-written output.
//   io::OutputFiles out;
//   out.create_directories(dir);
//   out.write(dir / "a.h", header);
//   out.write_with(dir / "run.csv", [&](const auto& tmp) { sim::write_run_csv(tmp, run); });
//   out.commit();
#pragma once

#include <filesystem>
#include <functional>
#include <string_view>
#include <vector>

namespace rmpc::io {

class OutputFiles {
 public:
  using Writer = std::function<void(const std::filesystem::path& temporary)>;

  OutputFiles() = default;
  ~OutputFiles();
  OutputFiles(const OutputFiles&) = delete;
  OutputFiles& operator=(const OutputFiles&) = delete;

  // Creates dir and its missing parents; those it created are removed again (when empty) unless
  // commit() succeeds. Throws std::runtime_error naming dir.
  void create_directories(const std::filesystem::path& dir);

  // Writes text to the temporary of path. Throws std::runtime_error naming path.
  void write(const std::filesystem::path& path, std::string_view text);
  // Calls write_to with the temporary of path; what it throws is rethrown as std::runtime_error
  // naming path instead of the temporary (std::bad_alloc is rethrown as it is). Each path may be
  // given once.
  void write_with(const std::filesystem::path& path, const Writer& write_to);

  // Flushes every temporary to the disk and renames it over its path; when one cannot be put in
  // place (a directory in the way, a failed rename), those already renamed are restored and
  // std::runtime_error names the file. Once committed, nothing more may be written; after a
  // failed write, commit() throws std::logic_error.
  void commit();

 private:
  struct Entry {
    std::filesystem::path path, temporary, backup;  // backup: empty unless path existed
  };
  std::filesystem::path temporary_beside(const std::filesystem::path& path,
                                         std::string_view suffix);
  void check_replaceable(const Entry& e) const;
  void back_up(Entry& e);
  void rename_all();
  void discard() noexcept;

  std::vector<Entry> entries_;
  std::vector<std::filesystem::path> created_dirs_;  // outermost first
  bool committed_ = false;
  bool failed_ = false;  // a write failed: the set is incomplete and cannot be committed
};

}  // namespace rmpc::io
