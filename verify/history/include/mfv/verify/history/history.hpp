// The history of a suite's runs in one SQLite file (mfverify history): runs recorded by commit,
// read back as results files for compare, and drawn as trends.
//
// The file is identified by SQLite's application id (kApplicationId) and versioned by its user
// version (kSchemaVersion); the schema and its migrations are in docs/formats.md, "History".
// Journal mode WAL with a busy timeout: several processes may record into one file at once (each
// run one transaction). A file that is not a history database, a damaged one, an empty file, or
// one of a newer schema is refused (InputError naming the file) and never written to.
#pragma once

#include "mfv/verify/reports/compare.hpp"
#include "mfv/verify/reports/results.hpp"

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

struct sqlite3;

namespace mfv::verify::history {

inline constexpr int kSchemaVersion = 2;
inline constexpr std::int32_t kApplicationId = 0x4D465648;  ///< "MFVH"

/// One recorded run (the runs table).
struct Run {
  std::int64_t id = 0;
  std::string commit, date, date_utc, label, suite, suite_sha256;
  int format = 0;  ///< the results format it was recorded from
  std::optional<double> seconds;
  std::size_t pass = 0, fail = 0, error = 0, skipped = 0;
  std::string recorded_utc;  ///< when it was recorded
  std::string mfverify_version, tolerances_sha256, compiler, machine;  ///< schema 2 (empty for runs recorded before)
};

/// A date as `history record --date` takes it, ISO 8601: YYYY-MM-DD, or YYYY-MM-DDTHH:MM[:SS]
/// with an optional Z or +HH:MM / -HH:MM (no zone: UTC). Returns it in UTC as
/// YYYY-MM-DDTHH:MM:SSZ (the order of the history); InputError naming the option otherwise.
std::string utc_of_iso_date(const std::string& date);

class Database {
 public:
  enum class Access {
    read,    ///< the file must exist
    record,  ///< created (schema kSchemaVersion) when it does not exist
  };
  /// Opens a history database; an older schema is migrated in one transaction. InputError naming
  /// the file: missing (read), empty, not an SQLite database or damaged, another application's
  /// database, a newer schema.
  static Database open(const std::string& path, Access access);
  Database(Database&& other) noexcept;
  Database& operator=(Database&&) = delete;
  Database(const Database&) = delete;
  ~Database();

  const std::string& path() const { return path_; }
  int schema_version() const { return schema_; }

  /// Records a run (one transaction); returns it.
  Run record(const ResultsFile& results, const std::string& commit, const std::string& date, const std::string& label);

  /// The runs, in the history's order (date, then the order they were recorded), of one suite
  /// when `suite` is not empty.
  std::vector<Run> runs(const std::string& suite = "") const;

  /// The run REF names: "#N" the run with id N; else the latest run whose label or commit is REF,
  /// or failing that whose commit starts with REF (at least 4 characters, one commit only).
  /// Only runs of `suite` when it is not empty. InputError saying what REF matched otherwise.
  Run resolve(const std::string& ref, const std::string& suite = "") const;

  /// A run's checks as a results file (path "DB#N (commit C, LABEL)"), for compare_results. Messages are kept for
  /// checks that did not pass only.
  ResultsFile results(const Run& run) const;

 private:
  Database(std::string path, sqlite3* db, int schema) : path_(std::move(path)), db_(db), schema_(schema) {}
  std::string path_;
  sqlite3* db_ = nullptr;
  int schema_ = 0;
};

/// Creates a database of an older schema at `path` (which must not exist): what tests of the
/// migrations start from. InputError for a version that never was.
void create_with_schema(const std::string& path, int version);

/// The table `history show` prints: one line per run.
std::string runs_table(const std::vector<Run>& runs);

struct HistoryReport {
  std::vector<std::string> files;  ///< every file written
  std::size_t runs = 0, plots = 0;
};

/// Writes out_dir/index.md and index.html with the trends over the runs of one suite (the only
/// one in the database, or `suite`): check counts by status, the suite's time, per scheme the
/// worst error / tolerance of its passing checks up to 1 (those of claimed properties) and the
/// observed orders of its convergence checks; the table of runs with what changed from the run
/// before (compare_results with `policy`). `command`, when given, is named as the command that
/// regenerates it. InputError when the database holds no run of the suite, or several suites and
/// none was chosen.
HistoryReport write_history_report(const Database& db, const std::string& out_dir, const std::string& suite, const ComparePolicy& policy,
                                   const std::string& command = "");

}  // namespace mfv::verify::history
