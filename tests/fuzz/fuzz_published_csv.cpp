// libFuzzer target: published-value tables (verify/references/src/published.cpp load_published, read by
// `mfverify report --seed --published FILE`; a path: the input is written to a scratch file).
#include "fuzz_common.hpp"

#include "mfv/verify/references/published.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const auto path = mfv::fuzz::write_scratch("published.csv", mfv::fuzz::as_text(data, size));
  mfv::fuzz::expect_input_error_only([&] {
    for (const auto& p : mfv::verify::load_published(path)) (void)mfv::verify::half_unit(p);
  });
  return 0;
}
