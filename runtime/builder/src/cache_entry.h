// CacheEntry: one package's directory in the package cache, <cache>/<name>-<code hash>/, with the
// generated sources, the compiled library lib<name>.so, its manifest lib<name>.so.manifest (the
// package's build id, and the library's size and content hash) and the last build's log. The
// manifest is written after a successful compilation only, so a library is trusted exactly when
// its bytes are those its manifest records for the expected package.
//
// A CacheEntry holds the directory's advisory lock (flock on its .lock file) for its lifetime, so
// processes that check, build and install the same package take turns. Every file is written
// under a temporary name and renamed into place, so a build that is killed leaves nothing that
// problem() accepts; the next build removes what it left.
#pragma once

#include <filesystem>
#include <string>

namespace rmpc::builder {

class CacheEntry {
 public:
  // Creates the directory if needed and waits for its lock. Throws std::runtime_error naming the
  // path and the cause.
  CacheEntry(const std::filesystem::path& dir, const std::string& name, std::string build_id);
  ~CacheEntry();
  CacheEntry(const CacheEntry&) = delete;
  CacheEntry& operator=(const CacheEntry&) = delete;

  const std::filesystem::path& library() const { return so_; }
  // Whether anything is at the library's or the manifest's place, right or wrong.
  bool occupied() const;
  // Why the library cannot be trusted, naming it; empty when it is a regular file whose size and
  // content hash are those its manifest records for this entry's build id.
  std::string problem() const;
  // Writes the sources (and one that defines <name>_build_id), compiles them with compiler and
  // installs the library and its manifest in place of whatever was there. Throws
  // std::runtime_error naming the compiler when it cannot be run, with its output when it fails,
  // and naming the path and the cause when a file cannot be written.
  void build(const std::string& header, const std::string& source, const std::string& compiler);

 private:
  void remove_leftovers() const;
  // Compiles the sources into so, the compiler's output into build.log.
  void compile(const std::string& compiler, const std::filesystem::path& so) const;
  // Renames the library so into its place, then writes its manifest.
  void install(const std::filesystem::path& so, const std::string& compiler) const;

  std::filesystem::path dir_, so_, manifest_, log_, source_, id_source_;
  std::string name_, build_id_;
  int lock_ = -1;
};

}  // namespace rmpc::builder
