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
  std::string file;

  void exec(const std::string& sql) {
    char* err = nullptr;
    if (sqlite3_exec(db, sql.c_str(), nullptr, nullptr, &err) != SQLITE_OK) {
      const std::string msg = err ? err : sqlite3_errmsg(db);
      sqlite3_free(err);
      throw std::runtime_error(fmt::format("{}: {}", file, msg));
    }
  }
  bool has_campaign() {
    Statement s(db, "SELECT count(*) FROM sqlite_master WHERE type = 'table' AND name = 'campaign'",
                file);
    return s.step() && sqlite3_column_int(s.get(), 0) > 0;
  }
  void create(const CampaignIdentity& id) {
    exec("BEGIN IMMEDIATE");
    try {
      std::string cols;
      for (const char* c : kIdentityColumns) cols += fmt::format(", {} TEXT NOT NULL", c);
      exec(fmt::format("CREATE TABLE campaign (id INTEGER PRIMARY KEY CHECK (id = 1){})", cols));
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
  void check(const CampaignIdentity& id) {
    Statement s(db,
                "SELECT spec_name, spec_text, base_text, arm_fingerprint, code_fingerprint FROM "
                "campaign WHERE id = 1",
                file);
    if (!s.step()) throw std::runtime_error(fmt::format("{}: its campaign table is empty", file));
    const auto values = identity_values(id);
    for (std::size_t i = 0; i < values.size(); ++i)
      if (s.column_text(static_cast<int>(i)) != *values[i])
        throw std::runtime_error(fmt::format(
            "{} holds the results of {} ('{}'): refusing to resume into it; give another --out",
            file, what_differs(i), s.column_text(0)));
  }
};

ResultStore::ResultStore(const std::filesystem::path& path, const CampaignIdentity& identity)
    : impl_(std::make_unique<Impl>()) {
  impl_->file = path.string();
  std::error_code ec;
  if (std::filesystem::exists(path, ec) && !std::filesystem::is_regular_file(path, ec))
    throw std::runtime_error(fmt::format("{}: not a regular file", impl_->file));
  if (sqlite3_open_v2(impl_->file.c_str(), &impl_->db, SQLITE_OPEN_READWRITE | SQLITE_OPEN_CREATE,
                      nullptr) != SQLITE_OK) {
    const std::string msg = impl_->db ? sqlite3_errmsg(impl_->db) : "out of memory";
    sqlite3_close(impl_->db);
    throw std::runtime_error(fmt::format("{}: cannot open: {}", impl_->file, msg));
  }
  try {
    // A killed process loses nothing committed; only a crash of the machine itself could.
    impl_->exec("PRAGMA synchronous = NORMAL");
    // Another program reading the file (sqlite3, a report) holds it briefly: wait for it.
    sqlite3_busy_timeout(impl_->db, 10000);
    if (impl_->has_campaign())
      impl_->check(identity);
    else
      impl_->create(identity);
  } catch (...) {
    sqlite3_close(impl_->db);
    throw;
  }
}

ResultStore::~ResultStore() {
  sqlite3_close(impl_->db);
}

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
  std::string names = "family, seed, controller";
  for (const RunColumn& c : run_columns()) names += fmt::format(", {}", c.name);
  Statement s(impl_->db,
              fmt::format("SELECT {} FROM runs ORDER BY family, seed, controller", names),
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
