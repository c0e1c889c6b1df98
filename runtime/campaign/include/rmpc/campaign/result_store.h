// ResultStore: a campaign's results in an SQLite file: a `campaign` table with what the runs
// were made from (the spec's and the base scenario's text, the arm and code fingerprints, and the
// spec file's path, which is not part of the identity) and a `runs` table, one row per finished run
// (RunRecord), keyed by (family, seed, controller). Each run is written in its own transaction, so
// a campaign killed at any point (even by SIGKILL) keeps every run it finished and none
// half-written; started again, it runs only what is missing. A file made from another campaign is
// refused, never mixed.
#pragma once

#include <cstdint>
#include <filesystem>
#include <memory>
#include <string>
#include <tuple>
#include <vector>

#include "rmpc/campaign/run_record.h"

namespace rmpc::campaign {

struct CampaignIdentity {
  std::string spec_name;
  std::string spec_text;
  std::string base_text;
  std::string arm_fingerprint;   // config::arm_fingerprint
  std::string code_fingerprint;  // code_fingerprint()
};

// A fingerprint of the running program (its executable's bytes): results from another build
// may differ, so they are not resumed into.
std::string code_fingerprint();

using RunKey = std::tuple<std::string, std::int64_t, std::string>;  // family, seed, controller

class ResultStore {
 public:
  // Opens `path`, creating the tables when it is new (or empty), and records `spec_file` (made
  // absolute) as the spec's latest place: a spec moved elsewhere with the same text still
  // resumes. Throws std::runtime_error naming the file when it is not an SQLite database, cannot
  // be written, or holds another campaign (saying which of spec, base scenario, arm or code
  // differs).
  ResultStore(const std::filesystem::path& path, const CampaignIdentity& identity,
              const std::filesystem::path& spec_file);
  // Opens an existing store for reading only: nothing is created or written. Throws
  // std::runtime_error naming the file when it is missing, not a regular file, not the results
  // of rmpc campaign, or holds a write a killed process left unfinished (which only a writer
  // can roll back).
  static ResultStore read_only(const std::filesystem::path& path);
  ~ResultStore();
  ResultStore(ResultStore&&) noexcept;
  ResultStore& operator=(ResultStore&&) noexcept;
  ResultStore(const ResultStore&) = delete;
  ResultStore& operator=(const ResultStore&) = delete;

  const std::filesystem::path& file() const;
  CampaignIdentity identity() const;
  // The spec file's absolute path as last recorded; empty in a store made before it was kept.
  std::filesystem::path spec_file() const;

  std::vector<RunKey> finished() const;
  // One transaction; not thread-safe (the campaign serialises its workers' inserts).
  void insert(const RunRecord& record);
  // Every run, ordered by family, seed and controller.
  std::vector<RunRecord> records() const;

 private:
  struct Impl;
  ResultStore();
  std::unique_ptr<Impl> impl_;
};

// The runs as CSV text: the key, then run_columns() in order (empty for a missing value).
std::string runs_csv(const std::vector<RunRecord>& records);

}  // namespace rmpc::campaign
