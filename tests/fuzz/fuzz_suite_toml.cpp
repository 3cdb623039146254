// libFuzzer target: the suite reader (verify/suite/src/suite.cpp load_suite) and the tolerance-policy
// reader (load_tolerances); both take a path, so the input is written to a scratch directory
// that also holds a valid tolerance policy, tolerances.toml, for suites that name it.
#include "fuzz_common.hpp"

#include "mfv/verify/suite/suite.hpp"

namespace {

const char* const kTolerances = R"(# valid policy for suites under fuzzing
[reproduction]
relative = 64
absolute = 64
rationale = "fuzz"
[moments]
relative = 64
absolute = 64
rationale = "fuzz"
[reference]
relative = 64
absolute = 64
rationale = "fuzz"
[same_as]
relative = 64
absolute = 64
rationale = "fuzz"
)";

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  static const bool ready = [] {
    mfv::fuzz::write_scratch("tolerances.toml", kTolerances);
    return true;
  }();
  (void)ready;
  const auto path = mfv::fuzz::write_scratch("suite.toml", mfv::fuzz::as_text(data, size));
  mfv::fuzz::expect_input_error_only([&] { (void)mfv::verify::load_suite(path); });
  mfv::fuzz::expect_input_error_only([&] { (void)mfv::verify::load_tolerances(path); });
  return 0;
}
