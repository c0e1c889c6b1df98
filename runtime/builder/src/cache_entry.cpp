#include "cache_entry.h"

#include <fcntl.h>
#include <spawn.h>
#include <sys/file.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include <fmt/format.h>

#include <algorithm>
#include <cerrno>
#include <charconv>
#include <cstdint>
#include <cstring>
#include <stdexcept>
#include <string_view>
#include <system_error>
#include <utility>
#include <vector>

#include "rmpc/config/fnv1a.h"

extern char** environ;

namespace rmpc::builder {
namespace {

namespace fs = std::filesystem;

constexpr std::string_view kManifestHeader = "rmpc solver package manifest 1";
// A manifest is four short lines; anything longer is not one.
constexpr long kManifestMaxBytes = 4096;
// How much of the compiler's output an error quotes; all of it stays in build.log.
constexpr long kQuotedOutputBytes = 16384;

std::runtime_error failure(std::string_view what, const fs::path& path, int err) {
  return std::runtime_error(
      fmt::format("cannot write {} '{}': {}", what, path.string(), std::strerror(err)));
}

void rename_into(const fs::path& from, const fs::path& target, std::string_view what) {
  if (::rename(from.c_str(), target.c_str()) != 0) throw failure(what, target, errno);
}

// A file descriptor, closed when it goes out of scope.
class Fd {
 public:
  explicit Fd(int fd) : fd_(fd) {}
  ~Fd() {
    if (fd_ >= 0) ::close(fd_);
  }
  Fd(const Fd&) = delete;
  Fd& operator=(const Fd&) = delete;
  int get() const { return fd_; }
  // Closes now, to see the errors close reports.
  bool close() { return ::close(std::exchange(fd_, -1)) == 0; }

 private:
  int fd_;
};

// A temporary name beside a file, removed when it goes out of scope unless renamed into place.
// Names are unique per process, and processes take turns under the entry's lock.
class TempFile {
 public:
  explicit TempFile(const fs::path& target)
      : path_(fmt::format("{}.tmp.{}", target.string(), static_cast<long>(::getpid()))) {}
  ~TempFile() { ::unlink(path_.c_str()); }
  TempFile(const TempFile&) = delete;
  TempFile& operator=(const TempFile&) = delete;
  const fs::path& path() const { return path_; }
  void rename_to(const fs::path& target, std::string_view what) const {
    rename_into(path_, target, what);
  }

 private:
  fs::path path_;
};

int create(const fs::path& p, int flags) {
  return ::open(p.c_str(), flags | O_CREAT | O_TRUNC | O_CLOEXEC | O_NOFOLLOW, 0644);
}

bool write_all(int fd, std::string_view data) {
  while (!data.empty()) {
    const ssize_t n = ::write(fd, data.data(), data.size());
    if (n < 0 && errno == EINTR) continue;
    if (n == 0) errno = EIO;
    if (n <= 0) return false;
    data.remove_prefix(static_cast<std::size_t>(n));
  }
  return true;
}

void write_atomically(const fs::path& target, std::string_view text, std::string_view what) {
  const TempFile tmp(target);
  Fd fd(create(tmp.path(), O_WRONLY));
  if (fd.get() < 0 || !write_all(fd.get(), text) || !fd.close()) throw failure(what, target, errno);
  tmp.rename_to(target, what);
}

// Up to max bytes at offset of fd; an empty string when they cannot be read.
std::string read_at(int fd, long offset, long max) {
  std::string text(static_cast<std::size_t>(max), '\0');
  std::size_t got = 0;
  while (got < text.size()) {
    const ssize_t n = ::pread(fd, text.data() + got, text.size() - got,
                              static_cast<off_t>(offset + static_cast<long>(got)));
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0) break;
    got += static_cast<std::size_t>(n);
  }
  text.resize(got);
  return text;
}

struct Content {
  std::uint64_t size = 0, hash = 0;
};

// Reads the size and FNV-1a hash of the regular file at p through one descriptor (which follows
// no symbolic link and waits on no pipe); returns empty when it could, else the cause.
std::string content_of(const fs::path& p, Content& c) {
  Fd fd(::open(p.c_str(), O_RDONLY | O_CLOEXEC | O_NOFOLLOW | O_NONBLOCK));
  struct stat st {};
  if (fd.get() < 0 || ::fstat(fd.get(), &st) != 0) return std::strerror(errno);
  if (!S_ISREG(st.st_mode)) return "not a regular file";
  config::Fnv1a h;
  std::vector<char> buf(1 << 16);
  for (;;) {
    const ssize_t n = ::read(fd.get(), buf.data(), buf.size());
    if (n < 0 && errno == EINTR) continue;
    if (n < 0) return std::strerror(errno);
    if (n == 0) break;
    h.update(std::string_view(buf.data(), static_cast<std::size_t>(n)));
    c.size += static_cast<std::uint64_t>(n);
  }
  c.hash = h.value();
  return {};
}

struct Manifest {
  std::string package;
  Content content;
};

std::string manifest_text(const Manifest& m) {
  return fmt::format("{}\npackage {}\nsize {}\nfnv1a {:016x}\n", kManifestHeader, m.package,
                     m.content.size, m.content.hash);
}

bool parse_number(std::string_view s, int base, std::uint64_t& out) {
  const auto r = std::from_chars(s.data(), s.data() + s.size(), out, base);
  return !s.empty() && r.ec == std::errc() && r.ptr == s.data() + s.size();
}

// Reads a manifest as manifest_text writes it; empty when it is one, else what is wrong.
std::string parse_manifest(std::string_view text, Manifest& m) {
  bool header = false, package = false, size = false, hash = false;
  while (!text.empty()) {
    const std::size_t end = text.find('\n');
    if (end == std::string_view::npos) return "its last line is cut";
    const std::string_view line = text.substr(0, end);
    text.remove_prefix(end + 1);
    const std::size_t space = line.find(' ');
    const std::string_view key = line.substr(0, space);
    const std::string_view value = space == line.npos ? "" : line.substr(space + 1);
    if (!header) {
      if (line != kManifestHeader)
        return "it does not start with '" + std::string(kManifestHeader) + "'";
      header = true;
    } else if (key == "package" && !package) {
      m.package = value;
      package = true;
    } else if (key == "size" && !size) {
      if (!(size = parse_number(value, 10, m.content.size))) return "its size is not a number";
    } else if (key == "fnv1a" && !hash) {
      if (!(hash = value.size() == 16 && parse_number(value, 16, m.content.hash)))
        return "its fnv1a is not 16 hexadecimal digits";
    } else {
      return fmt::format("unexpected line '{}'", line);
    }
  }
  return package && size && hash ? std::string() : "it lacks the package, size or fnv1a line";
}

// Reads the manifest of the library so; empty when it is one, else what is wrong, naming it.
std::string read_manifest(const fs::path& manifest, const fs::path& so, Manifest& m) {
  Fd fd(::open(manifest.c_str(), O_RDONLY | O_CLOEXEC | O_NOFOLLOW | O_NONBLOCK));
  struct stat st {};
  if (fd.get() < 0 && errno == ENOENT)
    return fmt::format("'{}' has no manifest '{}'", so.string(), manifest.string());
  if (fd.get() < 0 || ::fstat(fd.get(), &st) != 0)
    return fmt::format("the manifest '{}' cannot be read: {}", manifest.string(),
                       std::strerror(errno));
  if (!S_ISREG(st.st_mode) || st.st_size > kManifestMaxBytes)
    return fmt::format("the manifest '{}' is not a regular file of at most {} bytes",
                       manifest.string(), kManifestMaxBytes);
  if (const std::string bad = parse_manifest(read_at(fd.get(), 0, kManifestMaxBytes), m);
      !bad.empty())
    return fmt::format("the manifest '{}' is not one: {}", manifest.string(), bad);
  return {};
}

// Runs argv with its standard output and error into the descriptor log; returns its exit status
// (128 + the signal when one killed it), or -1 with spawn_errno set when it could not start.
int run(const std::vector<std::string>& argv, int log, int& spawn_errno) {
  posix_spawn_file_actions_t actions;
  posix_spawn_file_actions_init(&actions);
  posix_spawn_file_actions_adddup2(&actions, log, 1);
  posix_spawn_file_actions_adddup2(&actions, log, 2);
  std::vector<char*> args;
  args.reserve(argv.size() + 1);
  for (const auto& a : argv) args.push_back(const_cast<char*>(a.c_str()));
  args.push_back(nullptr);
  pid_t pid = 0;
  spawn_errno = posix_spawnp(&pid, args[0], &actions, nullptr, args.data(), environ);
  posix_spawn_file_actions_destroy(&actions);
  if (spawn_errno != 0) return -1;
  int status = 0;
  while (waitpid(pid, &status, 0) < 0 && errno == EINTR) {
  }
  return WIFEXITED(status) ? WEXITSTATUS(status)
                           : 128 + (WIFSIGNALED(status) ? WTERMSIG(status) : 0);
}

}  // namespace

CacheEntry::CacheEntry(const fs::path& dir, const std::string& name, std::string build_id)
    : dir_(dir),
      so_(dir / ("lib" + name + ".so")),
      manifest_(dir / ("lib" + name + ".so.manifest")),
      log_(dir / "build.log"),
      source_(dir / (name + ".c")),
      id_source_(dir / (name + "_build_id.c")),
      name_(name),
      build_id_(std::move(build_id)) {
  std::error_code ec;
  fs::create_directories(dir_, ec);
  if (ec)
    throw std::runtime_error(
        fmt::format("cannot create the package cache '{}': {}", dir_.string(), ec.message()));
  const fs::path lock = dir_ / ".lock";
  lock_ = ::open(lock.c_str(), O_RDWR | O_CREAT | O_CLOEXEC | O_NOFOLLOW, 0644);
  // A cache others made read-only can still be read, under its existing lock file.
  if (lock_ < 0 && (errno == EACCES || errno == EROFS))
    lock_ = ::open(lock.c_str(), O_RDONLY | O_CLOEXEC | O_NOFOLLOW);
  int err = lock_ < 0 ? errno : 0;
  while (lock_ >= 0 && ::flock(lock_, LOCK_EX) != 0)
    if ((err = errno) != EINTR) ::close(std::exchange(lock_, -1));
  if (lock_ < 0)
    throw std::runtime_error(fmt::format("cannot lock the package cache entry '{}': {}",
                                         lock.string(), std::strerror(err)));
}

CacheEntry::~CacheEntry() {
  if (lock_ >= 0) ::close(lock_);
}

bool CacheEntry::occupied() const {
  struct stat st {};
  return ::lstat(so_.c_str(), &st) == 0 || ::lstat(manifest_.c_str(), &st) == 0;
}

std::string CacheEntry::problem() const {
  const std::string so = so_.string(), manifest = manifest_.string();
  struct stat st {};
  if (::lstat(so_.c_str(), &st) != 0)
    return errno == ENOENT ? fmt::format("'{}' is missing", so)
                           : fmt::format("'{}' cannot be examined: {}", so, std::strerror(errno));
  if (S_ISDIR(st.st_mode)) return fmt::format("'{}' is a directory, not a shared object", so);
  if (!S_ISREG(st.st_mode)) return fmt::format("'{}' is not a regular file", so);

  Manifest m;
  if (std::string bad = read_manifest(manifest_, so_, m); !bad.empty()) return bad;
  if (m.package != build_id_)
    return fmt::format("the manifest of '{}' is for package '{}', not '{}'", so, m.package,
                       build_id_);
  if (static_cast<std::uint64_t>(st.st_size) != m.content.size)
    return fmt::format("'{}' is {} bytes, its manifest says {}", so, st.st_size, m.content.size);

  Content c;
  if (const std::string bad = content_of(so_, c); !bad.empty())
    return fmt::format("'{}' cannot be read: {}", so, bad);
  if (c.size != m.content.size || c.hash != m.content.hash)
    return fmt::format("'{}' hashes to {:016x} ({} bytes), its manifest says {:016x} ({} bytes)",
                       so, c.hash, c.size, m.content.hash, m.content.size);
  return {};
}

void CacheEntry::remove_leftovers() const {
  std::error_code ec;
  for (const auto& e : fs::directory_iterator(dir_, ec)) {
    const std::string file = e.path().filename().string();
    std::error_code type_ec;
    // Leftovers are never trusted: removing them only keeps the cache small.
    if (file.find(".tmp.") != std::string::npos && !e.is_directory(type_ec)) {
      std::error_code remove_ec;
      fs::remove(e.path(), remove_ec);
    }
  }
}

void CacheEntry::build(const std::string& header, const std::string& source,
                       const std::string& compiler) {
  remove_leftovers();
  struct stat st {};
  if (::lstat(log_.c_str(), &st) == 0 && !S_ISREG(st.st_mode))
    throw std::runtime_error(fmt::format("cannot write the build log '{}': it is {}; remove it",
                                         log_.string(),
                                         S_ISDIR(st.st_mode) ? "a directory" : "not a file"));
  write_atomically(dir_ / (name_ + ".h"), header, "the generated header");
  write_atomically(source_, source, "the generated source");
  write_atomically(id_source_,
                   fmt::format("/* The package's identity, checked after it is loaded. */\n"
                               "const char {}_build_id[] = \"{}\";\n",
                               name_, build_id_),
                   "the build id's source");
  const TempFile so(so_);
  compile(compiler, so.path());
  install(so.path(), compiler);
}

void CacheEntry::compile(const std::string& compiler, const fs::path& so) const {
  const TempFile log(log_);
  Fd fd(create(log.path(), O_RDWR));
  if (fd.get() < 0) throw failure("the build log", log_, errno);
  int spawn_errno = 0;
  const int status = run({compiler, "-std=c99", "-O2", "-fPIC", "-shared", "-o", so.string(),
                          source_.string(), id_source_.string(), "-lm"},
                         fd.get(), spawn_errno);
  if (status < 0)
    throw std::runtime_error(
        fmt::format("cannot run the C compiler '{}': {} (set CC or install one)", compiler,
                    std::strerror(spawn_errno)));
  struct stat st {};
  const long size = ::fstat(fd.get(), &st) == 0 ? static_cast<long>(st.st_size) : 0;
  const long from = std::max(0L, size - kQuotedOutputBytes);
  const std::string output = read_at(fd.get(), from, size - from);
  if (!fd.close()) throw failure("the build log", log_, errno);
  log.rename_to(log_, "the build log");
  if (status != 0)
    throw std::runtime_error(
        fmt::format("the C compiler '{}' failed (exit {}) on '{}'; {}, all of it in '{}':\n{}",
                    compiler, status, source_.string(),
                    from > 0 ? "the end of its output" : "its output", log_.string(), output));
}

void CacheEntry::install(const fs::path& so, const std::string& compiler) const {
  Manifest m{build_id_, {}};
  if (const std::string bad = content_of(so, m.content); !bad.empty())
    throw std::runtime_error(
        fmt::format("the C compiler '{}' left no library '{}': {}", compiler, so.string(), bad));
  // What stands in the library's place is replaced; a directory cannot be renamed over.
  struct stat st {};
  if (::lstat(so_.c_str(), &st) == 0 && S_ISDIR(st.st_mode)) {
    std::error_code ec;
    fs::remove_all(so_, ec);
    if (ec)
      throw std::runtime_error(
          fmt::format("cannot replace the directory '{}': {}", so_.string(), ec.message()));
  }
  // The library first: an older manifest beside it matches only the same bytes.
  rename_into(so, so_, "the library");
  write_atomically(manifest_, manifest_text(m), "the manifest");
}

}  // namespace rmpc::builder
