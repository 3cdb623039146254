// History: runs recorded into SQLite come back as they went in (every field compare reads), in
// the order of their dates; references resolve as documented; a database of the first schema is
// migrated in place to the current one, keeping its runs, and ends with the schema a new one has;
// a damaged, empty, foreign, newer or non-SQLite file is refused naming it and left byte for byte
// as it was; the report draws the trends of two runs.
#define BOOST_TEST_MODULE history
#include "test_support.hpp"

#include "mfv/core/error.hpp"
#include "mfv/core/file.hpp"
#include "mfv/verify/history/history.hpp"

#include <sqlite3.h>

#include <filesystem>
#include <fstream>

#include <unistd.h>

namespace fs = std::filesystem;
using namespace mfv::verify;
using history::Database;

namespace {

void spit(const fs::path& p, const std::string& bytes) {
  std::ofstream out(p, std::ios::binary | std::ios::trunc);
  out << bytes;
}

struct Scratch {
  fs::path dir;
  Scratch() {
    std::string t = (fs::temp_directory_path() / "mfv-history.XXXXXX").string();
    BOOST_REQUIRE(::mkdtemp(t.data()));
    dir = t;
  }
  ~Scratch() {
    std::error_code ec;
    fs::remove_all(dir, ec);
  }
  std::string operator/(const std::string& name) const { return (dir / name).string(); }
};

StoredCheck check(std::string id, std::string type, std::string scheme, std::string status, double ratio) {
  StoredCheck c;
  c.id = std::move(id);
  c.type = std::move(type);
  c.scheme = std::move(scheme);
  c.status = std::move(status);
  c.worst_ratio = ratio;
  c.message = "said by " + c.id;
  return c;
}

ResultsFile run_of_suite(double grow, const std::string& reproduction_status) {
  ResultsFile r;
  r.path = "synthetic.json";
  r.suite = "default";
  r.suite_sha256 = "ab12";
  r.format = 3;
  r.seconds = 9.25;
  r.mfverify_version = "1.2.3";
  r.compiler = "gcc 12";
  r.machine = "Linux x86_64, 2 threads";
  auto rep = check("reproduction/1d/cspm/interior/d_x", "reproduction", "cspm", reproduction_status, 0.01 * grow);
  rep.claimed = 1;
  rep.achieved = reproduction_status == "pass" ? 1 : 0;
  auto conv = check("convergence/1d/rsph2/boundary", "convergence", "rsph2", "pass", 0.2);
  conv.observed_order = 2.0 / grow;
  auto skip = check("reference/2d/sph", "reference", "sph", "skipped", 0);
  skip.fails_the_run = true;
  r.checks = {rep, conv, skip, check("canary/mutant", "canary", "", "pass", 0)};
  return r;
}

void require_same(const ResultsFile& a, const ResultsFile& b) {
  BOOST_REQUIRE_EQUAL(a.checks.size(), b.checks.size());
  BOOST_TEST(a.suite == b.suite);
  BOOST_TEST(a.suite_sha256 == b.suite_sha256);
  BOOST_TEST(a.format == b.format);
  BOOST_TEST(a.seconds.value() == b.seconds.value());
  BOOST_TEST(a.mfverify_version == b.mfverify_version);
  BOOST_TEST(a.machine == b.machine);
  for (std::size_t k = 0; k < a.checks.size(); ++k) {
    const auto &x = a.checks[k], &y = b.checks[k];
    BOOST_TEST_CONTEXT(x.id) {
      BOOST_TEST(x.id == y.id);
      BOOST_TEST(x.type == y.type);
      BOOST_TEST(x.scheme == y.scheme);
      BOOST_TEST(x.status == y.status);
      BOOST_TEST(x.fails_the_run == y.fails_the_run);
      BOOST_TEST((x.claimed == y.claimed));
      BOOST_TEST((x.achieved == y.achieved));
      BOOST_TEST(x.worst_ratio == y.worst_ratio);  // bit for bit: SQLite's REAL is a double
      BOOST_TEST((x.observed_order == y.observed_order));
      BOOST_TEST(y.message == (x.status == "pass" ? std::string() : x.message));
    }
  }
}

/// The error message of f, which must throw InputError.
template <class F>
std::string refusal(F&& f) {
  try {
    f();
  } catch (const mfv::InputError& e) {
    return e.what();
  }
  BOOST_ERROR("no InputError");
  return "";
}

std::string schema_text(const std::string& path) {
  sqlite3* db = nullptr;
  BOOST_REQUIRE(sqlite3_open_v2(path.c_str(), &db, SQLITE_OPEN_READONLY, nullptr) == SQLITE_OK);
  sqlite3_stmt* s = nullptr;
  BOOST_REQUIRE(sqlite3_prepare_v2(db, "SELECT type, name, sql FROM sqlite_master ORDER BY name", -1, &s, nullptr) == SQLITE_OK);
  std::string out;
  while (sqlite3_step(s) == SQLITE_ROW)
    for (int k = 0; k < 3; ++k) {
      const auto* t = sqlite3_column_text(s, k);
      out += std::string(t ? reinterpret_cast<const char*>(t) : "") + "\n";
    }
  sqlite3_finalize(s);
  sqlite3_close(db);
  return out;
}

void sql(const std::string& path, const char* statements) {
  sqlite3* db = nullptr;
  BOOST_REQUIRE(sqlite3_open_v2(path.c_str(), &db, SQLITE_OPEN_READWRITE | SQLITE_OPEN_CREATE, nullptr) == SQLITE_OK);
  char* err = nullptr;
  const int rc = sqlite3_exec(db, statements, nullptr, nullptr, &err);
  BOOST_TEST_INFO(std::string(err ? err : ""));
  BOOST_REQUIRE(rc == SQLITE_OK);
  sqlite3_close(db);
}

}  // namespace

BOOST_AUTO_TEST_CASE(runs_come_back_as_recorded_in_the_order_of_their_dates) {
  Scratch tmp;
  const auto path = tmp / "h.db";
  const auto base = run_of_suite(1, "pass"), head = run_of_suite(50, "fail");
  {
    auto db = Database::open(path, Database::Access::record);
    BOOST_TEST(db.schema_version() == history::kSchemaVersion);
    // Recorded out of order: the head first, dated later.
    db.record(head, "bbbb2222", "2026-03-02T10:00:00+02:00", "branch");
    db.record(base, "aaaa1111", "2026-03-01", "main");
    db.record(base, "aaaa9999", "2026-03-02T07:30:00Z", "");
  }
  const auto db = Database::open(path, Database::Access::read);
  const auto runs = db.runs();
  BOOST_REQUIRE_EQUAL(runs.size(), 3u);
  BOOST_TEST(runs[0].commit == "aaaa1111");
  BOOST_TEST(runs[0].date_utc == "2026-03-01T00:00:00Z");
  BOOST_TEST(runs[1].commit == "aaaa9999");
  BOOST_TEST(runs[2].commit == "bbbb2222");
  BOOST_TEST(runs[2].date_utc == "2026-03-02T08:00:00Z");  // +02:00 taken off
  BOOST_TEST(runs[2].pass == 2u);
  BOOST_TEST(runs[2].fail == 1u);
  BOOST_TEST(runs[2].skipped == 1u);
  BOOST_TEST(runs[2].compiler == "gcc 12");

  require_same(base, db.results(runs[0]));
  require_same(head, db.results(runs[2]));

  // References: an id, a label, a commit, the start of one, and what is refused.
  BOOST_TEST(db.resolve("#1").commit == "bbbb2222");
  BOOST_TEST(db.resolve("main").commit == "aaaa1111");
  BOOST_TEST(db.resolve("branch").id == runs[2].id);
  BOOST_TEST(db.resolve("aaaa9999").id == runs[1].id);
  BOOST_TEST(db.resolve("bbbb").commit == "bbbb2222");
  BOOST_TEST(refusal([&] { db.resolve("aaaa"); }) == path + ": 'aaaa' is the start of several commits (aaaa1111, aaaa9999): name one");
  BOOST_TEST(refusal([&] { db.resolve("#7"); }) == path + ": no run #7");
  BOOST_TEST(refusal([&] { db.resolve("main", "other"); }).find("no run whose commit or label is 'main' of suite 'other'") != std::string::npos);

  // The runs read back compare as the files do.
  const auto c = compare_results(db.results(db.resolve("main")), db.results(db.resolve("branch")), ComparePolicy{});
  BOOST_TEST(c.worse());
  BOOST_TEST(comparison_summary(c) == "WORSE (1 newly failing, 1 achieved degree lowered, 1 observed order moved)");
}

BOOST_AUTO_TEST_CASE(iso_dates) {
  BOOST_TEST(history::utc_of_iso_date("2024-02-29") == "2024-02-29T00:00:00Z");
  BOOST_TEST(history::utc_of_iso_date("2026-12-31T23:30-01:00") == "2027-01-01T00:30:00Z");
  BOOST_TEST(history::utc_of_iso_date("2026-06-01 12:00:05") == "2026-06-01T12:00:05Z");
  for (const std::string bad : {"2023-02-29", "2026-13-01", "2026-1-01", "2026-01-01T25:00", "2026-01-01T10:00:00Q", "yesterday", ""})
    BOOST_TEST(refusal([&] { history::utc_of_iso_date(bad); }).rfind("option --date: '" + bad + "': ", 0) == 0, bad);
}

BOOST_AUTO_TEST_CASE(the_first_schema_is_migrated_in_place) {
  Scratch tmp;
  const auto old_path = tmp / "old.db", new_path = tmp / "new.db";
  history::create_with_schema(old_path, 1);
  // A run as the first schema stored it (it had no provenance columns).
  sql(old_path,
      "INSERT INTO runs(id, commit_id, date, date_utc, label, suite, suite_sha256, format, seconds, pass, fail, error, skipped,"
      " recorded_utc) VALUES(1, 'c0ffee', '2025-01-01', '2025-01-01T00:00:00Z', 'main', 'default', 'ab12', 2, 8.5, 1, 0, 0, 0,"
      " '2025-01-01T00:00:00Z');"
      "INSERT INTO checks(key, id, type, scheme) VALUES(1, 'reproduction/x', 'reproduction', 'cspm');"
      "INSERT INTO results(run_id, key, position, status, fails_the_run, claimed, achieved, worst_ratio, observed_order, message)"
      " VALUES(1, 1, 0, 'pass', 0, 1, 1, 0.25, NULL, '');");
  {
    auto db = Database::open(old_path, Database::Access::record);
    BOOST_TEST(db.schema_version() == history::kSchemaVersion);
    const auto runs = db.runs();
    BOOST_REQUIRE_EQUAL(runs.size(), 1u);
    BOOST_TEST(runs[0].commit == "c0ffee");
    BOOST_TEST(runs[0].mfverify_version.empty());
    const auto r = db.results(runs[0]);
    BOOST_REQUIRE_EQUAL(r.checks.size(), 1u);
    BOOST_TEST(r.checks[0].worst_ratio == 0.25);
    db.record(run_of_suite(1, "pass"), "d00d", "2025-02-01", "");
    BOOST_TEST(db.runs().size() == 2u);
  }
  (void)Database::open(new_path, Database::Access::record);
  BOOST_TEST(schema_text(old_path) == schema_text(new_path));  // migrating and creating give one schema
  BOOST_TEST(refusal([&] { history::create_with_schema(tmp / "x.db", history::kSchemaVersion + 1); }).find("there are schemas 1 to") !=
             std::string::npos);
}

BOOST_AUTO_TEST_CASE(bad_files_are_refused_and_left_as_they_are) {
  Scratch tmp;
  const auto good = tmp / "good.db";
  {
    auto db = Database::open(good, Database::Access::record);
    db.record(run_of_suite(1, "pass"), "aaaa1111", "2026-03-01", "main");
  }
  const std::string bytes = mfv::read_file(good);
  BOOST_REQUIRE(bytes.size() >= 4096);

  struct Bad {
    std::string name, contents, says;
  };
  std::vector<Bad> bad;
  bad.push_back({"empty.db", "", "an empty file, not a history database"});
  bad.push_back({"text.db", "run,commit\n1,abc\n", "not a history database (not an SQLite file"});
  bad.push_back({"truncated.db", bytes.substr(0, 100), "damaged history database"});
  std::string torn = bytes;
  for (std::size_t k = 4096 + 8; k < torn.size(); ++k) torn[k] = static_cast<char>(0xA5);  // every page but the first
  bad.push_back({"torn.db", torn, "damaged history database"});
  for (const auto& b : bad) spit(tmp / b.name, b.contents);

  const auto foreign = tmp / "foreign.db", newer = tmp / "newer.db";
  sql(foreign, "CREATE TABLE particles(x REAL, y REAL); INSERT INTO particles VALUES(1, 2);");
  bad.push_back({"foreign.db", mfv::read_file(foreign), "an SQLite database of another application (application id 0x0; tables: particles)"});
  spit(newer, bytes);
  sql(newer, "PRAGMA user_version = 99");
  bad.push_back({"newer.db", mfv::read_file(newer), "history schema 99 (written by a newer mfverify); this one reads schemas 1 to 2"});

  for (const auto& b : bad)
    for (const auto access : {Database::Access::read, Database::Access::record}) {
      BOOST_TEST_CONTEXT(b.name << (access == Database::Access::read ? " (read)" : " (record)")) {
        const auto path = tmp / b.name;
        const std::string said = refusal([&] {
          auto db = Database::open(path, access);
          (void)db.results(db.runs().at(0));
        });
        BOOST_TEST(said.rfind(path + ": ", 0) == 0, said);
        BOOST_TEST(said.find(b.says) != std::string::npos, said);
        BOOST_TEST(mfv::read_file(path) == b.contents);  // never rewritten
        BOOST_TEST(!fs::exists(path + "-wal"));
        BOOST_TEST(!fs::exists(path + "-journal"));
      }
    }
  BOOST_TEST(refusal([&] { Database::open(tmp / "absent.db", Database::Access::read); }) ==
             (tmp / "absent.db") + ": cannot open: no such file (mfverify history record creates one)");
  BOOST_TEST(!fs::exists(tmp / "absent.db"));
}

BOOST_AUTO_TEST_CASE(the_report_draws_two_runs) {
  Scratch tmp;
  const auto path = tmp / "h.db";
  {
    auto db = Database::open(path, Database::Access::record);
    db.record(run_of_suite(1, "pass"), "aaaa1111", "2026-03-01", "main");
    db.record(run_of_suite(50, "fail"), "bbbb2222", "2026-03-02", "branch");
  }
  const auto db = Database::open(path, Database::Access::read);
  const auto r = history::write_history_report(db, tmp / "report", "", ComparePolicy{}, "mfverify history report");
  BOOST_TEST(r.runs == 2u);
  BOOST_TEST(r.plots == 4u);  // counts, seconds, worst ratio, the orders of rsph2 (one scheme with a convergence check)
  const std::string html = mfv::read_file(tmp / "report/index.html");
  BOOST_TEST(html.find("<svg") != std::string::npos);
  BOOST_TEST(html.find("WORSE (1 newly failing, 1 achieved degree lowered, 1 observed order moved)") != std::string::npos);
  BOOST_TEST(html.find("aaaa1111 main") != std::string::npos);  // the runs' labels on the axes
  // The rsph2 order plot carries both runs' orders, 2 and 2/50.
  const std::string gp = mfv::read_file(tmp / "report/orders-rsph2.gp");
  BOOST_TEST(gp.find("0 2\n1 0.040000000000000001\n") != std::string::npos, gp);
  BOOST_TEST(refusal([&] { history::write_history_report(db, tmp / "r2", "other", ComparePolicy{}); }) ==
             path + ": no run of suite 'other' recorded");
}
