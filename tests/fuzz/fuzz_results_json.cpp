// libFuzzer target: the results-file reader (verify/reports/src/results.cpp read_results_file) of
// `mfverify run --rerun-failed FILE` and `mfverify compare`, and a file read compared with itself
// (a path: the input is written to a scratch file).
#include "fuzz_common.hpp"

#include "mfv/verify/reports/compare.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const auto path = mfv::fuzz::write_scratch("results.json", mfv::fuzz::as_text(data, size));
  mfv::fuzz::expect_input_error_only([&] {
    const auto r = mfv::verify::read_results_file(path);
    (void)mfv::verify::compare_results(r, r, {});
  });
  return 0;
}
