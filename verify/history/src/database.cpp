#include "mfv/verify/history/history.hpp"

#include "mfv/core/error.hpp"

#include <fmt/format.h>
#include <sqlite3.h>

#include <algorithm>
#include <array>
#include <cctype>
#include <cerrno>
#include <chrono>
#include <cstring>
#include <ctime>
#include <filesystem>
#include <set>

#include <sys/stat.h>
#include <unistd.h>

namespace mfv::verify::history {

namespace {

namespace fs = std::filesystem;

/// The schema, one step per version: kMigrations[k] takes a database of schema k to k + 1
/// (docs/formats.md, "History"). A step is never edited once released; a change is a new step.
constexpr std::array<const char*, kSchemaVersion> kMigrations{
    // 0 -> 1: runs, the checks by id (type and scheme), and each run's result per check.
    "CREATE TABLE runs(id INTEGER PRIMARY KEY, commit_id TEXT NOT NULL, date TEXT NOT NULL, date_utc TEXT NOT NULL,"
    " label TEXT NOT NULL, suite TEXT NOT NULL, suite_sha256 TEXT NOT NULL, format INTEGER NOT NULL, seconds REAL,"
    " pass INTEGER NOT NULL, fail INTEGER NOT NULL, error INTEGER NOT NULL, skipped INTEGER NOT NULL, recorded_utc TEXT NOT NULL);"
    "CREATE INDEX runs_in_order ON runs(suite, date_utc, id);"
    "CREATE TABLE checks(key INTEGER PRIMARY KEY, id TEXT NOT NULL UNIQUE, type TEXT NOT NULL, scheme TEXT NOT NULL);"
    "CREATE TABLE results(run_id INTEGER NOT NULL REFERENCES runs(id), key INTEGER NOT NULL REFERENCES checks(key),"
    " position INTEGER NOT NULL, status TEXT NOT NULL CHECK(status IN ('pass', 'fail', 'error', 'skipped')),"
    " fails_the_run INTEGER NOT NULL, claimed INTEGER, achieved INTEGER, worst_ratio REAL NOT NULL, observed_order REAL,"
    " message TEXT NOT NULL, PRIMARY KEY(run_id, key)) WITHOUT ROWID;",
    // 1 -> 2: the provenance of the run (results format 3).
    "ALTER TABLE runs ADD COLUMN mfverify_version TEXT NOT NULL DEFAULT '';"
    "ALTER TABLE runs ADD COLUMN tolerances_sha256 TEXT NOT NULL DEFAULT '';"
    "ALTER TABLE runs ADD COLUMN compiler TEXT NOT NULL DEFAULT '';"
    "ALTER TABLE runs ADD COLUMN machine TEXT NOT NULL DEFAULT '';",
};

constexpr int kBusyMilliseconds = 30000;

/// What SQLite said, as a sentence about the file.
[[noreturn]] void refuse(const std::string& path, sqlite3* db, int rc) {
  const std::string said = db ? sqlite3_errmsg(db) : sqlite3_errstr(rc);
  switch (rc & 0xff) {
    case SQLITE_NOTADB:
      throw InputError(path + ": not a history database (not an SQLite file: " + said + ")");
    case SQLITE_CORRUPT:
    case SQLITE_FORMAT:
    case SQLITE_RANGE:
    case SQLITE_MISMATCH:
    case SQLITE_CONSTRAINT:
      throw InputError(path + ": damaged history database (SQLite: " + said + "); it is left as it is");
    case SQLITE_BUSY:
    case SQLITE_LOCKED:
      throw InputError(fmt::format("{}: locked by another process for more than {} s (SQLite: {})", path, kBusyMilliseconds / 1000, said));
    default:
      throw InputError(path + ": " + said);
  }
}

/// One prepared statement.
class Statement {
 public:
  Statement(sqlite3* db, const std::string& path, const char* sql) : db_(db), path_(path) {
    const int rc = sqlite3_prepare_v2(db, sql, -1, &s_, nullptr);
    if (rc != SQLITE_OK) {
      // A table or column missing from a file that claims to be ours: damaged.
      if ((rc & 0xff) == SQLITE_ERROR)
        throw InputError(path + ": damaged history database (SQLite: " + sqlite3_errmsg(db) + "); it is left as it is");
      refuse(path, db, rc);
    }
  }
  Statement(const Statement&) = delete;
  Statement& operator=(const Statement&) = delete;
  ~Statement() { sqlite3_finalize(s_); }

  Statement& bind(int k, const std::string& v) { return check(sqlite3_bind_text(s_, k, v.c_str(), static_cast<int>(v.size()), SQLITE_TRANSIENT)); }
  Statement& bind(int k, std::int64_t v) { return check(sqlite3_bind_int64(s_, k, v)); }
  Statement& bind(int k, double v) { return check(sqlite3_bind_double(s_, k, v)); }
  template <class T>
  Statement& bind(int k, const std::optional<T>& v) {
    return v ? bind(k, static_cast<std::conditional_t<std::is_integral_v<T>, std::int64_t, double>>(*v)) : check(sqlite3_bind_null(s_, k));
  }
  /// The next row: true when there is one.
  bool step() {
    const int rc = sqlite3_step(s_);
    if (rc == SQLITE_ROW) return true;
    if (rc == SQLITE_DONE) return false;
    refuse(path_, db_, rc);
  }
  void reset() {
    sqlite3_reset(s_);
    sqlite3_clear_bindings(s_);
  }
  bool is_null(int k) const { return sqlite3_column_type(s_, k) == SQLITE_NULL; }
  std::int64_t integer(int k) const { return sqlite3_column_int64(s_, k); }
  double real(int k) const { return sqlite3_column_double(s_, k); }
  std::string text(int k) const {
    const auto* p = sqlite3_column_text(s_, k);
    return p ? std::string(reinterpret_cast<const char*>(p), static_cast<std::size_t>(sqlite3_column_bytes(s_, k))) : std::string();
  }
  std::optional<double> optional_real(int k) const { return is_null(k) ? std::nullopt : std::optional<double>(real(k)); }
  std::optional<int> optional_int(int k) const { return is_null(k) ? std::nullopt : std::optional<int>(static_cast<int>(integer(k))); }

 private:
  Statement& check(int rc) {
    if (rc != SQLITE_OK) refuse(path_, db_, rc);
    return *this;
  }
  sqlite3* db_;
  const std::string& path_;
  sqlite3_stmt* s_ = nullptr;
};

void execute(sqlite3* db, const std::string& path, const char* sql) {
  char* said = nullptr;
  const int rc = sqlite3_exec(db, sql, nullptr, nullptr, &said);
  if (rc == SQLITE_OK) return;
  const std::string what = said ? said : sqlite3_errstr(rc);
  sqlite3_free(said);
  if ((rc & 0xff) == SQLITE_ERROR) throw InputError(path + ": damaged history database (SQLite: " + what + "); it is left as it is");
  refuse(path, db, rc);
}

std::int64_t pragma(sqlite3* db, const std::string& path, const char* name) {
  Statement s(db, path, (std::string("PRAGMA ") + name).c_str());
  return s.step() ? s.integer(0) : 0;
}

/// A write transaction (BEGIN IMMEDIATE: it waits for other writers, up to the busy timeout);
/// rolled back unless committed.
class Transaction {
 public:
  Transaction(sqlite3* db, const std::string& path) : db_(db), path_(path) { execute(db, path, "BEGIN IMMEDIATE"); }
  void commit() {
    execute(db_, path_, "COMMIT");
    open_ = false;
  }
  ~Transaction() {
    if (open_) sqlite3_exec(db_, "ROLLBACK", nullptr, nullptr, nullptr);
  }

 private:
  sqlite3* db_;
  const std::string& path_;
  bool open_ = true;
};

sqlite3* open_connection(const std::string& path, int flags) {
  sqlite3* db = nullptr;
  const int rc = sqlite3_open_v2(path.c_str(), &db, flags, nullptr);
  if (rc != SQLITE_OK) {
    const std::string said = db ? sqlite3_errmsg(db) : sqlite3_errstr(rc);
    sqlite3_close(db);
    throw InputError(path + ": cannot open: " + said);
  }
  sqlite3_extended_result_codes(db, 1);
  sqlite3_busy_timeout(db, kBusyMilliseconds);
  return db;
}

/// Applies the migrations from schema `from` to `to` (inside the caller's transaction).
void migrate(sqlite3* db, const std::string& path, int from, int to) {
  for (int k = from; k < to; ++k) execute(db, path, kMigrations[static_cast<std::size_t>(k)]);
  execute(db, path, fmt::format("PRAGMA application_id = {}; PRAGMA user_version = {}", kApplicationId, to).c_str());
}

/// Writes a new database of schema `version` at `path`, whole or not at all: built under a
/// temporary name beside it and linked into place, so that no process sees it half made. False
/// when another process created `path` first (that file is then opened instead).
bool create_database(const std::string& path, int version) {
  const fs::path target(path);
  const fs::path dir = target.parent_path().empty() ? fs::path(".") : target.parent_path();
  std::string temp = (dir / ("." + target.filename().string() + ".XXXXXX")).string();
  const int fd = mkstemp(temp.data());
  if (fd < 0) throw InputError(path + ": cannot create: " + std::strerror(errno));
  const mode_t mask = ::umask(0);  // a new file's usual permissions, not mkstemp's 0600
  ::umask(mask);
  ::fchmod(fd, 0666 & ~mask);
  ::close(fd);
  bool linked = false;
  try {
    sqlite3* db = open_connection(temp, SQLITE_OPEN_READWRITE);
    try {
      execute(db, path, "PRAGMA journal_mode = WAL");
      Transaction t(db, path);
      migrate(db, path, 0, version);
      t.commit();
    } catch (...) {
      sqlite3_close(db);
      throw;
    }
    sqlite3_close(db);  // the last connection: the WAL is checkpointed and removed
    if (::link(temp.c_str(), path.c_str()) == 0) linked = true;
    else if (errno != EEXIST) throw InputError(path + ": cannot create: " + std::strerror(errno));
  } catch (...) {
    std::error_code ec;
    fs::remove(temp, ec);
    throw;
  }
  std::error_code ec;
  fs::remove(temp, ec);
  return linked;
}

bool valid_status(const std::string& s) { return s == "pass" || s == "fail" || s == "error" || s == "skipped"; }

std::string now_utc() {
  const std::time_t t = std::chrono::system_clock::to_time_t(std::chrono::system_clock::now());
  std::tm tm{};
  gmtime_r(&t, &tm);
  return fmt::format("{:04}-{:02}-{:02}T{:02}:{:02}:{:02}Z", tm.tm_year + 1900, tm.tm_mon + 1, tm.tm_mday, tm.tm_hour, tm.tm_min, tm.tm_sec);
}

constexpr const char* kRunColumns =
    "id, commit_id, date, date_utc, label, suite, suite_sha256, format, seconds, pass, fail, error, skipped, recorded_utc,"
    " mfverify_version, tolerances_sha256, compiler, machine";

Run run_of(const Statement& s) {
  Run r;
  r.id = s.integer(0);
  r.commit = s.text(1);
  r.date = s.text(2);
  r.date_utc = s.text(3);
  r.label = s.text(4);
  r.suite = s.text(5);
  r.suite_sha256 = s.text(6);
  r.format = static_cast<int>(s.integer(7));
  r.seconds = s.optional_real(8);
  r.pass = static_cast<std::size_t>(std::max<std::int64_t>(0, s.integer(9)));
  r.fail = static_cast<std::size_t>(std::max<std::int64_t>(0, s.integer(10)));
  r.error = static_cast<std::size_t>(std::max<std::int64_t>(0, s.integer(11)));
  r.skipped = static_cast<std::size_t>(std::max<std::int64_t>(0, s.integer(12)));
  r.recorded_utc = s.text(13);
  r.mfverify_version = s.text(14);
  r.tolerances_sha256 = s.text(15);
  r.compiler = s.text(16);
  r.machine = s.text(17);
  return r;
}

}  // namespace

std::string utc_of_iso_date(const std::string& date) {
  const auto bad = [&](const std::string& why) {
    return InputError("option --date: '" + date + "': " + why +
                      " (expected ISO 8601: YYYY-MM-DD or YYYY-MM-DDTHH:MM[:SS] with an optional Z or +HH:MM)");
  };
  const auto digits = [&](std::size_t at, std::size_t n) {
    if (at + n > date.size()) throw bad("too short");
    int v = 0;
    for (std::size_t k = at; k < at + n; ++k) {
      if (!std::isdigit(static_cast<unsigned char>(date[k]))) throw bad("not a date");
      v = 10 * v + (date[k] - '0');
    }
    return v;
  };
  const auto expect = [&](std::size_t at, char c) {
    if (at >= date.size() || date[at] != c) throw bad("not a date");
  };
  std::tm tm{};
  tm.tm_year = digits(0, 4) - 1900;
  expect(4, '-');
  tm.tm_mon = digits(5, 2) - 1;
  expect(7, '-');
  tm.tm_mday = digits(8, 2);
  std::size_t at = 10;
  long offset = 0;
  if (at < date.size()) {
    if (date[at] != 'T' && date[at] != ' ') throw bad("not a date");
    tm.tm_hour = digits(at + 1, 2);
    expect(at + 3, ':');
    tm.tm_min = digits(at + 4, 2);
    at += 6;
    if (at < date.size() && date[at] == ':') {
      tm.tm_sec = digits(at + 1, 2);
      at += 3;
    }
    if (at < date.size() && date[at] == 'Z') {
      ++at;
    } else if (at < date.size() && (date[at] == '+' || date[at] == '-')) {
      const int hh = digits(at + 1, 2);
      expect(at + 3, ':');
      const int mm = digits(at + 4, 2);
      if (hh > 23 || mm > 59) throw bad("no such time zone offset");
      offset = (date[at] == '+' ? 1 : -1) * (hh * 3600L + mm * 60L);
      at += 6;
    }
    if (at != date.size()) throw bad("not a date");
  }
  if (tm.tm_mon > 11 || tm.tm_mday < 1 || tm.tm_hour > 23 || tm.tm_min > 59 || tm.tm_sec > 59) throw bad("no such date or time");
  const int year = tm.tm_year + 1900, month = tm.tm_mon + 1;
  const bool leap = (year % 4 == 0 && year % 100 != 0) || year % 400 == 0;
  constexpr std::array<int, 12> days{31, 28, 31, 30, 31, 30, 31, 31, 30, 31, 30, 31};
  if (tm.tm_mday > days[static_cast<std::size_t>(tm.tm_mon)] + (month == 2 && leap)) throw bad("no such date");
  const std::time_t t = timegm(&tm) - offset;
  std::tm u{};
  gmtime_r(&t, &u);
  return fmt::format("{:04}-{:02}-{:02}T{:02}:{:02}:{:02}Z", u.tm_year + 1900, u.tm_mon + 1, u.tm_mday, u.tm_hour, u.tm_min, u.tm_sec);
}

Database Database::open(const std::string& path, Access access) {
  std::error_code ec;
  if (!fs::exists(path, ec)) {
    if (access == Access::read) throw InputError(path + ": cannot open: no such file (mfverify history record creates one)");
    create_database(path, kSchemaVersion);
  }
  if (fs::is_directory(path, ec)) throw InputError(path + ": is a directory, not a history database");
  if (fs::file_size(path, ec) == 0 && !ec)
    throw InputError(path + ": an empty file, not a history database (mfverify history record creates one where no file is)");
  sqlite3* db = open_connection(path, SQLITE_OPEN_READWRITE);
  try {
    // Identify the file before anything is written to it.
    const auto app = pragma(db, path, "application_id");
    const auto schema = pragma(db, path, "user_version");
    if (app != kApplicationId) {
      Statement tables(db, path, "SELECT name FROM sqlite_master WHERE type = 'table' ORDER BY name LIMIT 4");
      std::string names;
      for (int k = 0; tables.step(); ++k) names += (k ? ", " : "") + (k < 3 ? tables.text(0) : std::string("..."));
      throw InputError(fmt::format("{}: an SQLite database of another application (application id {:#x}; tables: {}), not an mfverify "
                                   "history; it is left as it is",
                                   path, static_cast<std::uint32_t>(app), names.empty() ? "none" : names));
    }
    if (schema > kSchemaVersion)
      throw InputError(fmt::format("{}: history schema {} (written by a newer mfverify); this one reads schemas 1 to {}", path, schema,
                                   kSchemaVersion));
    if (schema < 1) throw InputError(fmt::format("{}: damaged history database (schema version {}); it is left as it is", path, schema));
    int version = static_cast<int>(schema);
    if (access == Access::record) {
      // Ours: WAL, so that concurrent writers wait for each other instead of failing (a file
      // made by mfverify is in WAL already; one copied through a tool that reset it is not).
      std::string mode;
      {
        Statement s(db, path, "PRAGMA journal_mode");
        if (s.step()) mode = s.text(0);
      }  // (finalized: a statement still open is a read transaction, in which the mode cannot change)
      if (mode != "wal") execute(db, path, "PRAGMA journal_mode = WAL");
    }
    if (version < kSchemaVersion) {
      Transaction t(db, path);
      version = static_cast<int>(pragma(db, path, "user_version"));  // another process may have migrated it meanwhile
      if (version < kSchemaVersion) migrate(db, path, version, kSchemaVersion);
      t.commit();
      version = kSchemaVersion;
    }
    // The tables and columns every command reads: a file that lacks them is damaged.
    Statement probe(db, path,
                    "SELECT r.id, r.machine, c.key, c.id, c.type, c.scheme, s.position, s.status, s.fails_the_run, s.claimed, s.achieved,"
                    " s.worst_ratio, s.observed_order, s.message FROM runs r, checks c, results s LIMIT 0");
    probe.step();
    return Database(path, db, version);
  } catch (...) {
    sqlite3_close(db);
    throw;
  }
}

Database::Database(Database&& other) noexcept : path_(std::move(other.path_)), db_(other.db_), schema_(other.schema_) { other.db_ = nullptr; }

Database::~Database() { sqlite3_close(db_); }

Run Database::record(const ResultsFile& results, const std::string& commit, const std::string& date, const std::string& label) {
  if (commit.empty()) throw InputError("option --commit: an id of the commit the run was made on, got an empty one");
  Run run;
  run.commit = commit;
  run.date = date.empty() ? now_utc() : date;
  run.date_utc = utc_of_iso_date(run.date);
  run.label = label;
  run.suite = results.suite;
  run.suite_sha256 = results.suite_sha256;
  run.format = results.format;
  run.seconds = results.seconds;
  for (const auto& c : results.checks)
    (c.status == "pass" ? run.pass : c.status == "fail" ? run.fail : c.status == "error" ? run.error : run.skipped) += 1;
  run.recorded_utc = now_utc();
  run.mfverify_version = results.mfverify_version;
  run.tolerances_sha256 = results.tolerances_sha256;
  run.compiler = results.compiler;
  run.machine = results.machine;

  Transaction t(db_, path_);
  {
    Statement insert(db_, path_,
                     "INSERT INTO runs(commit_id, date, date_utc, label, suite, suite_sha256, format, seconds, pass, fail, error, skipped,"
                     " recorded_utc, mfverify_version, tolerances_sha256, compiler, machine)"
                     " VALUES(?1, ?2, ?3, ?4, ?5, ?6, ?7, ?8, ?9, ?10, ?11, ?12, ?13, ?14, ?15, ?16, ?17)");
    insert.bind(1, run.commit).bind(2, run.date).bind(3, run.date_utc).bind(4, run.label).bind(5, run.suite).bind(6, run.suite_sha256);
    insert.bind(7, std::int64_t{run.format}).bind(8, run.seconds);
    insert.bind(9, static_cast<std::int64_t>(run.pass)).bind(10, static_cast<std::int64_t>(run.fail));
    insert.bind(11, static_cast<std::int64_t>(run.error)).bind(12, static_cast<std::int64_t>(run.skipped));
    insert.bind(13, run.recorded_utc).bind(14, run.mfverify_version).bind(15, run.tolerances_sha256).bind(16, run.compiler);
    insert.bind(17, run.machine);
    insert.step();
  }
  run.id = sqlite3_last_insert_rowid(db_);
  Statement find(db_, path_, "SELECT key FROM checks WHERE id = ?1");
  Statement add(db_, path_, "INSERT INTO checks(id, type, scheme) VALUES(?1, ?2, ?3)");
  Statement result(db_, path_,
                   "INSERT INTO results(run_id, key, position, status, fails_the_run, claimed, achieved, worst_ratio, observed_order,"
                   " message) VALUES(?1, ?2, ?3, ?4, ?5, ?6, ?7, ?8, ?9, ?10)");
  std::int64_t position = 0;
  for (const auto& c : results.checks) {
    find.reset();
    find.bind(1, c.id);
    std::int64_t key = 0;
    if (find.step()) {
      key = find.integer(0);
    } else {
      add.reset();
      add.bind(1, c.id).bind(2, c.type).bind(3, c.scheme);
      add.step();
      key = sqlite3_last_insert_rowid(db_);
    }
    result.reset();
    result.bind(1, run.id).bind(2, key).bind(3, position++).bind(4, c.status).bind(5, std::int64_t{c.fails_the_run});
    result.bind(6, c.claimed).bind(7, c.achieved).bind(8, c.worst_ratio).bind(9, c.observed_order);
    result.bind(10, c.status == "pass" ? std::string() : c.message);
    result.step();
  }
  t.commit();
  return run;
}

std::vector<Run> Database::runs(const std::string& suite) const {
  const std::string sql = fmt::format("SELECT {} FROM runs WHERE ?1 = '' OR suite = ?1 ORDER BY date_utc, id", kRunColumns);
  Statement s(db_, path_, sql.c_str());
  s.bind(1, suite);
  std::vector<Run> out;
  while (s.step()) out.push_back(run_of(s));
  return out;
}

Run Database::resolve(const std::string& ref, const std::string& suite) const {
  const std::string of_suite = suite.empty() ? std::string() : " of suite '" + suite + "'";
  const auto all = runs(suite);
  if (!ref.empty() && ref[0] == '#') {
    const std::string digits = ref.substr(1);
    if (!digits.empty() && digits.size() < 19 && std::all_of(digits.begin(), digits.end(), [](char c) { return c >= '0' && c <= '9'; })) {
      const std::int64_t id = std::stoll(digits);
      for (const auto& r : all)
        if (r.id == id) return r;
    }
    throw InputError(fmt::format("{}: no run {}{}", path_, ref, of_suite));
  }
  const Run* exact = nullptr;
  for (const auto& r : all)
    if (r.label == ref || r.commit == ref) exact = &r;  // the latest in the history's order
  if (exact) return *exact;
  const Run* prefixed = nullptr;
  std::set<std::string> commits;
  if (ref.size() >= 4)
    for (const auto& r : all)
      if (r.commit.rfind(ref, 0) == 0) {
        prefixed = &r;
        commits.insert(r.commit);
      }
  if (commits.size() > 1) {
    std::string list;
    for (const auto& c : commits) list += (list.empty() ? "" : ", ") + c;
    throw InputError(fmt::format("{}: '{}' is the start of several commits ({}): name one", path_, ref, list));
  }
  if (prefixed) return *prefixed;
  throw InputError(fmt::format("{}: no run whose commit or label is '{}'{} (mfverify history show --db {} lists them)", path_, ref, of_suite,
                               path_));
}

ResultsFile Database::results(const Run& run) const {
  ResultsFile r;
  r.path = fmt::format("{}#{} (commit {}{})", path_, run.id, run.commit, run.label.empty() ? "" : ", " + run.label);
  r.suite = run.suite;
  r.suite_sha256 = run.suite_sha256;
  r.format = run.format;
  r.seconds = run.seconds;
  r.mfverify_version = run.mfverify_version;
  r.tolerances_sha256 = run.tolerances_sha256;
  r.compiler = run.compiler;
  r.machine = run.machine;
  Statement s(db_, path_,
              "SELECT c.id, c.type, c.scheme, s.status, s.fails_the_run, s.claimed, s.achieved, s.worst_ratio, s.observed_order, s.message"
              " FROM results s JOIN checks c ON c.key = s.key WHERE s.run_id = ?1 ORDER BY s.position");
  s.bind(1, run.id);
  std::set<std::string> seen;
  while (s.step()) {
    StoredCheck c;
    c.id = s.text(0);
    c.type = s.text(1);
    c.scheme = s.text(2);
    c.status = s.text(3);
    if (!valid_status(c.status) || !seen.insert(c.id).second)
      throw InputError(fmt::format("{}: damaged history database (run {}, check {}); it is left as it is", path_, run.id, c.id));
    c.fails_the_run = s.integer(4) != 0;
    c.claimed = s.optional_int(5);
    c.achieved = s.optional_int(6);
    c.worst_ratio = s.real(7);
    c.observed_order = s.optional_real(8);
    c.message = s.text(9);
    r.checks.push_back(std::move(c));
  }
  return r;
}

void create_with_schema(const std::string& path, int version) {
  if (version < 1 || version > kSchemaVersion)
    throw InputError(fmt::format("history schema {}: there are schemas 1 to {}", version, kSchemaVersion));
  std::error_code ec;
  if (fs::exists(path, ec)) throw InputError(path + ": exists (a database of an older schema is made only where no file is)");
  if (!create_database(path, version)) throw InputError(path + ": created by another process meanwhile");
}

}  // namespace mfv::verify::history
