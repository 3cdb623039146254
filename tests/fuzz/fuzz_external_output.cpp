// libFuzzer target: the parser of an external (subprocess) scheme's output CSV
// (verify/schemes/src/external.cpp parse_external_output). The first byte chooses the particle count
// (0..15) and the declared outputs (value; value, d_x; value, d_x, d_y, d_xx, d_xy, d_yy); the
// rest is the output file.
#include "fuzz_common.hpp"

#include "mfv/verify/schemes/external.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  if (size < 1) return 0;
  const std::size_t n_particles = data[0] & 0x0f;
  static const std::vector<std::vector<std::string>> kOutputs{
      {"value"}, {"value", "d_x"}, {"value", "d_x", "d_y", "d_xx", "d_xy", "d_yy"}, {"value", "d_x"}};
  const auto& outputs = kOutputs[(data[0] >> 4) & 0x03];
  const std::string text(reinterpret_cast<const char*>(data + 1), size - 1);
  mfv::fuzz::expect_input_error_only([&] {
    const auto ev = mfv::verify::parse_external_output(text, "output", n_particles, outputs);
    if (ev.values.size() != n_particles || ev.cond.size() != n_particles || ev.status.size() != n_particles) {
      std::fprintf(stderr, "fuzz_external_output: result sizes differ from the particle count\n");
      std::abort();
    }
  });
  return 0;
}
