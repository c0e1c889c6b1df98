#include "rmpc/campaign/result_store.h"

#include <fmt/format.h>
#include <sqlite3.h>

#include <cmath>
#include <fstream>
#include <stdexcept>
#include <system_error>
#include <type_traits>

#include "rmpc/config/fnv1a.h"

namespace rmpc::campaign {
namespace {

// One prepared statement, finalised on scope exit.
class Statement {
 public:
  Statement(sqlite3* db, const std::string& sql, const std::string& file) : file_(file) {
    if (sqlite3_prepare_v2(db, sql.c_str(), -1, &stmt_, nullptr) != SQLITE_OK)
      throw std::runtime_error(fmt::format("{}: {}", file, sqlite3_errmsg(db)));
  }
  ~Statement() { sqlite3_finalize(stmt_); }
  Statement(const Statement&) = delete;
  Statement& operator=(const Statement&) = delete;
  sqlite3_stmt* get() const { return stmt_; }
  // true while there is a row.
  bool step() {
    const int rc = sqlite3_step(stmt_);
    if (rc == SQLITE_ROW) return true;
    if (rc == SQLITE_DONE) return false;
    throw std::runtime_error(
        fmt::format("{}: {}", file_, sqlite3_errmsg(sqlite3_db_handle(stmt_))));
  }
  void text(int i, const std::string& s) {
    sqlite3_bind_text(stmt_, i, s.c_str(), static_cast<int>(s.size()), SQLITE_TRANSIENT);
  }
  std::string column_text(int i) const {
    const auto* p = reinterpret_cast<const char*>(sqlite3_column_text(stmt_, i));
    return p ? std::string(p, static_cast<std::size_t>(sqlite3_column_bytes(stmt_, i)))
             : std::string();
  }

 private:
  sqlite3_stmt* stmt_ = nullptr;
  std::string file_;
};

// Where the spec was last run from: not part of the identity, so a moved spec still resumes.
constexpr const char* kSpecFileColumn = "spec_file TEXT NOT NULL DEFAULT ''";

const char* const kIdentityColumns[] = {"spec_name", "spec_text", "base_text", "arm_fingerprint",
                                        "code_fingerprint"};

std::vector<const std::string*> identity_values(const CampaignIdentity& id) {
  return {&id.spec_name, &id.spec_text, &id.base_text, &id.arm_fingerprint, &id.code_fingerprint};
}

std::string runs_schema() {
  std::string cols = "family TEXT NOT NULL, seed INTEGER NOT NULL, controller TEXT NOT NULL";
  for (const RunColumn& c : run_columns())
    cols += fmt::format(", {} {}", c.name,
                        std::holds_alternative<long RunRecord::*>(c.field) ? "INTEGER" : "REAL");
  return fmt::format("CREATE TABLE runs ({}, PRIMARY KEY (family, seed, controller))", cols);
}

// The key and the figures, as records() reads them.
std::string record_columns() {
  std::string names = "family, seed, controller";
  for (const RunColumn& c : run_columns()) names += fmt::format(", {}", c.name);
  return names;
}

std::string what_differs(std::size_t column) {
  switch (column) {
    case 0:
    case 1:
      return "another campaign spec";
    case 2:
      return "another base scenario";
    case 3:
      return "another arm";
    default:
      return "another build of rmpc (code fingerprint)";
  }
}

}  // namespace

std::string code_fingerprint() {
  std::ifstream in("/proc/self/exe", std::ios::binary);
  if (!in) throw std::runtime_error("cannot read the running program for its code fingerprint");
  config::Fnv1a h;  // over the executable's bytes
  char buf[1 << 16];
  while (in.read(buf, sizeof buf) || in.gcount() > 0) {
    h.update(std::string_view(buf, static_cast<std::size_t>(in.gcount())));
    if (!in) break;
  }
  return fmt::format("{:016x}", h.value());
}

struct ResultStore::Impl {
  sqlite3* db = nullptr;
  std::filesystem::path path;
  std::string file;

  ~Impl() { sqlite3_close(db); }

  void exec(const std::string& sql) {
    char* err = nullptr;
    if (sqlite3_exec(db, sql.c_str(), nullptr, nullptr, &err) != SQLITE_OK) {
      const std::string msg = err ? err : sqlite3_errmsg(db);
      sqlite3_free(err);
      throw std::runtime_error(fmt::format("{}: {}", file, msg));
    }
  }
  bool has_table(const char* name) {
    Statement s(db, "SELECT count(*) FROM sqlite_master WHERE type = 'table' AND name = ?", file);
    s.text(1, name);
    return s.step() && sqlite3_column_int(s.get(), 0) > 0;
  }
  bool has_spec_file_column() {
    Statement s(db, "SELECT count(*) FROM pragma_table_info('campaign') WHERE name = 'spec_file'",
                file);
    return s.step() && sqlite3_column_int(s.get(), 0) > 0;
  }
  void create(const CampaignIdentity& id) {
    exec("BEGIN IMMEDIATE");
    try {
      std::string cols;
      for (const char* c : kIdentityColumns) cols += fmt::format(", {} TEXT NOT NULL", c);
      exec(fmt::format("CREATE TABLE campaign (id INTEGER PRIMARY KEY CHECK (id = 1){}, {})", cols,
                       kSpecFileColumn));
      exec(runs_schema());
      Statement ins(db,
                    "INSERT INTO campaign (id, spec_name, spec_text, base_text, arm_fingerprint, "
                    "code_fingerprint) VALUES (1, ?, ?, ?, ?, ?)",
                    file);
      int i = 1;
      for (const std::string* v : identity_values(id)) ins.text(i++, *v);
      ins.step();
      exec("COMMIT");
    } catch (...) {
      sqlite3_exec(db, "ROLLBACK", nullptr, nullptr, nullptr);
      throw;
    }
  }
  // The spec's latest place; a store made before the column existed gains it.
  void record_spec_file(const std::filesystem::path& spec_file) {
    if (!has_spec_file_column())
      exec(fmt::format("ALTER TABLE campaign ADD COLUMN {}", kSpecFileColumn));
    Statement s(db, "UPDATE campaign SET spec_file = ? WHERE id = 1", file);
    s.text(1, std::filesystem::absolute(spec_file).lexically_normal().string());
    s.step();
  }
  CampaignIdentity stored_identity() {
    Statement s(db,
                "SELECT spec_name, spec_text, base_text, arm_fingerprint, code_fingerprint FROM "
                "campaign WHERE id = 1",
                file);
    if (!s.step()) throw std::runtime_error(fmt::format("{}: its campaign table is empty", file));
    return {s.column_text(0), s.column_text(1), s.column_text(2), s.column_text(3),
            s.column_text(4)};
  }
  void check(const CampaignIdentity& id) {
    const CampaignIdentity stored = stored_identity();
    const auto want = identity_values(id), have = identity_values(stored);
    for (std::size_t i = 0; i < want.size(); ++i)
      if (*have[i] != *want[i])
        throw std::runtime_error(fmt::format(
            "{} holds the results of {} ('{}'): refusing to resume into it; give another --out",
            file, what_differs(i), stored.spec_name));
  }
  // A read-only store must be a campaign's: both tables and its one campaign row.
  void check_is_campaign() {
    try {
      if (!has_table("campaign") || !has_table("runs"))
        throw std::runtime_error("it has no campaign and runs tables");
      stored_identity();
      // Every column records() reads (a statement naming a missing one does not prepare).
      Statement(db, fmt::format("SELECT {} FROM runs LIMIT 1", record_columns()), file).step();
    } catch (const std::runtime_error& e) {
      // A process killed while it wrote leaves a hot journal, which only a writer rolls back.
      if (sqlite3_extended_errcode(db) == SQLITE_READONLY_ROLLBACK)
        throw std::runtime_error(fmt::format(
            "{}: holds a write left unfinished by a killed process (its journal {}-journal): "
            "start the campaign again (rmpc campaign rolls it back and resumes) before reading it",
            file, file));
      std::string why = e.what();
      if (why.starts_with(file + ": ")) why.erase(0, file.size() + 2);
      throw std::runtime_error(fmt::format("{}: not the results of rmpc campaign ({})", file, why));
    }
  }
};

ResultStore::ResultStore() : impl_(std::make_unique<Impl>()) {}

ResultStore::ResultStore(const std::filesystem::path& path, const CampaignIdentity& identity,
                         const std::filesystem::path& spec_file)
    : impl_(std::make_unique<Impl>()) {
  impl_->path = path;
  impl_->file = path.string();
  std::error_code ec;
  if (std::filesystem::exists(path, ec) && !std::filesystem::is_regular_file(path, ec))
    throw std::runtime_error(fmt::format("{}: not a regular file", impl_->file));
  // On a throw, Impl's destructor closes the database.
  if (sqlite3_open_v2(impl_->file.c_str(), &impl_->db, SQLITE_OPEN_READWRITE | SQLITE_OPEN_CREATE,
                      nullptr) != SQLITE_OK)
    throw std::runtime_error(fmt::format("{}: cannot open: {}", impl_->file,
                                         impl_->db ? sqlite3_errmsg(impl_->db) : "out of memory"));
  // A killed process loses nothing committed; only a crash of the machine itself could.
  impl_->exec("PRAGMA synchronous = NORMAL");
  // Another program reading the file (sqlite3, a report) holds it briefly: wait for it.
  sqlite3_busy_timeout(impl_->db, 10000);
  if (impl_->has_table("campaign"))
    impl_->check(identity);
  else
    impl_->create(identity);
  impl_->record_spec_file(spec_file);
}

ResultStore ResultStore::read_only(const std::filesystem::path& path) {
  ResultStore store;
  Impl& impl = *store.impl_;
  impl.path = path;
  impl.file = path.string();
  std::error_code ec;
  if (!std::filesystem::exists(path, ec))
    throw std::runtime_error(fmt::format("{}: no such file", impl.file));
  if (!std::filesystem::is_regular_file(path, ec))
    throw std::runtime_error(fmt::format("{}: not a regular file", impl.file));
  // Read-only: SQLite creates no file (not even a journal) and writes nothing.
  if (sqlite3_open_v2(impl.file.c_str(), &impl.db, SQLITE_OPEN_READONLY, nullptr) != SQLITE_OK)
    throw std::runtime_error(fmt::format("{}: cannot open: {}", impl.file,
                                         impl.db ? sqlite3_errmsg(impl.db) : "out of memory"));
  sqlite3_busy_timeout(impl.db, 10000);  // a campaign may be committing a run
  impl.check_is_campaign();
  return store;
}

ResultStore::ResultStore(ResultStore&&) noexcept = default;
ResultStore& ResultStore::operator=(ResultStore&&) noexcept = default;

const std::filesystem::path& ResultStore::file() const {
  return impl_->path;
}

CampaignIdentity ResultStore::identity() const {
  return impl_->stored_identity();
}

std::filesystem::path ResultStore::spec_file() const {
  if (!impl_->has_spec_file_column()) return {};
  Statement s(impl_->db, "SELECT spec_file FROM campaign WHERE id = 1", impl_->file);
  return s.step() ? std::filesystem::path(s.column_text(0)) : std::filesystem::path();
}

ResultStore::~ResultStore() = default;

std::vector<RunKey> ResultStore::finished() const {
  Statement s(impl_->db, "SELECT family, seed, controller FROM runs", impl_->file);
  std::vector<RunKey> out;
  while (s.step())
    out.emplace_back(s.column_text(0), sqlite3_column_int64(s.get(), 1), s.column_text(2));
  return out;
}

void ResultStore::insert(const RunRecord& r) {
  std::string names = "family, seed, controller", marks = "?, ?, ?";
  for (const RunColumn& c : run_columns()) {
    names += fmt::format(", {}", c.name);
    marks += ", ?";
  }
  Statement s(impl_->db, fmt::format("INSERT OR IGNORE INTO runs ({}) VALUES ({})", names, marks),
              impl_->file);
  s.text(1, r.family);
  sqlite3_bind_int64(s.get(), 2, r.seed);
  s.text(3, r.controller);
  int i = 4;
  for (const RunColumn& c : run_columns()) {
    if (const auto* l = std::get_if<long RunRecord::*>(&c.field)) {
      sqlite3_bind_int64(s.get(), i++, r.**l);
    } else {
      const double v = r.*std::get<double RunRecord::*>(c.field);
      if (std::isfinite(v))
        sqlite3_bind_double(s.get(), i++, v);
      else
        sqlite3_bind_null(s.get(), i++);
    }
  }
  s.step();  // autocommit: one transaction
}

std::vector<RunRecord> ResultStore::records() const {
  Statement s(
      impl_->db,
      fmt::format("SELECT {} FROM runs ORDER BY family, seed, controller", record_columns()),
      impl_->file);
  std::vector<RunRecord> out;
  while (s.step()) {
    RunRecord r;
    r.family = s.column_text(0);
    r.seed = sqlite3_column_int64(s.get(), 1);
    r.controller = s.column_text(2);
    int i = 3;
    for (const RunColumn& c : run_columns()) {
      if (const auto* l = std::get_if<long RunRecord::*>(&c.field))
        r.** l = static_cast<long>(sqlite3_column_int64(s.get(), i));
      else
        r.*std::get<double RunRecord::*>(c.field) = sqlite3_column_type(s.get(), i) == SQLITE_NULL
                                                        ? c.absent
                                                        : sqlite3_column_double(s.get(), i);
      ++i;
    }
    out.push_back(std::move(r));
  }
  return out;
}

std::string runs_csv(const std::vector<RunRecord>& records) {
  std::string out = "family,seed,controller";
  for (const RunColumn& c : run_columns()) out += fmt::format(",{}", c.name);
  out += '\n';
  for (const RunRecord& r : records) {
    out += fmt::format("{},{},{}", r.family, r.seed, r.controller);
    for (const RunColumn& c : run_columns()) {
      if (const auto* l = std::get_if<long RunRecord::*>(&c.field)) {
        out += fmt::format(",{}", r.**l);
      } else {
        const double v = r.*std::get<double RunRecord::*>(c.field);
        out += std::isfinite(v) ? fmt::format(",{:.17g}", v) : std::string(",");
      }
    }
    out += '\n';
  }
  return out;
}

}  // namespace rmpc::campaign
