// libFuzzer target: the results-file readers, that of `mfverify run --rerun-failed FILE`
// (verify/reports/src/results.cpp failed_ids_from_json) and that of `mfverify compare`
// (verify/reports/src/compare.cpp read_results_file; a path: the input is written to a scratch file).
#include "fuzz_common.hpp"

#include "mfv/verify/reports/compare.hpp"
#include "mfv/verify/reports/results.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const auto path = mfv::fuzz::write_scratch("results.json", mfv::fuzz::as_text(data, size));
  mfv::fuzz::expect_input_error_only([&] { (void)mfv::verify::failed_ids_from_json(path); });
  mfv::fuzz::expect_input_error_only([&] {
    const auto r = mfv::verify::read_results_file(path);
    (void)mfv::verify::compare_results(r, r, {});
  });
  return 0;
}
