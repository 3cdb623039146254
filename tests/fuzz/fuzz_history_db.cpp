// libFuzzer target: the history database reader (verify/history/src/database.cpp) of `mfverify
// history`: a file opened as a history (identified, migrated when of schema 1), its runs listed,
// each read back as a results file and compared with itself, a reference resolved (a path: the
// input is written to a scratch file; SQLite's own WAL files beside it are removed first).
#include "fuzz_common.hpp"

#include "mfv/verify/history/history.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const auto path = mfv::fuzz::write_scratch("history.db", mfv::fuzz::as_text(data, size));
  std::error_code ec;
  std::filesystem::remove(path + "-wal", ec);
  std::filesystem::remove(path + "-shm", ec);
  mfv::fuzz::expect_input_error_only([&] {
    using mfv::verify::history::Database;
    const auto db = Database::open(path, Database::Access::read);
    const auto runs = db.runs();
    (void)mfv::verify::history::runs_table(runs);
    for (const auto& r : runs) {
      const auto f = db.results(r);
      (void)mfv::verify::compare_results(f, f, {});
    }
    if (!runs.empty()) (void)db.resolve(runs.back().commit);
  });
  return 0;
}
