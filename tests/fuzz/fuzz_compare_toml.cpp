// libFuzzer target: the policy reader of `mfverify compare` (verify/reports/src/compare.cpp
// read_compare_policy; a path: the input is written to a scratch file).
#include "fuzz_common.hpp"

#include "mfv/verify/reports/compare.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const auto path = mfv::fuzz::write_scratch("compare.toml", mfv::fuzz::as_text(data, size));
  mfv::fuzz::expect_input_error_only([&] { (void)mfv::verify::read_compare_policy(path); });
  return 0;
}
