// libFuzzer target: the particle CSV parser (lib/particles), dispatched as `mfverify eval`
// does: particle_csv_dimension, then parse_particle_csv<Dim, Scalar> for that dimension in both
// scalars (long double, the reference, and double, --precision double). A parsed set must
// format (format_particle_csv) to text that parses back to the same particles.
#include "fuzz_common.hpp"

#include "mfv/particles/csv.hpp"

#include <optional>

namespace {

template <int Dim, typename Scalar>
void parse_and_roundtrip(std::string_view text) {
  std::optional<mfv::ParticleSet<Dim, Scalar>> set;
  mfv::fuzz::expect_input_error_only([&] { set = mfv::parse_particle_csv<Dim, Scalar>(text, "input.csv"); });
  if (!set) return;
  // What `generate` writes of an accepted set must be accepted again, with the same values.
  mfv::fuzz::expect_no_error("round trip of an accepted particle set", [&] {
    const auto again = mfv::parse_particle_csv<Dim, Scalar>(mfv::format_particle_csv(*set), "roundtrip.csv");
    if (again.size() != set->size() || again.positions != set->positions || again.volumes != set->volumes ||
        again.sides != set->sides || again.field_names != set->field_names || again.fields != set->fields) {
      std::fprintf(stderr, "fuzz_particle_csv: round trip changed the particles\n");
      std::abort();
    }
  });
}

template <int Dim>
void parse_dim(std::string_view text) {
  parse_and_roundtrip<Dim, long double>(text);
  parse_and_roundtrip<Dim, double>(text);
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string_view text = mfv::fuzz::as_text(data, size);
  int dim = 0;
  mfv::fuzz::expect_input_error_only([&] { dim = mfv::particle_csv_dimension(text, "input.csv"); });
  switch (dim) {
    case 1: parse_dim<1>(text); break;
    case 2: parse_dim<2>(text); break;
    case 3: parse_dim<3>(text); break;
    case 0: break;  // refused by particle_csv_dimension
    default: std::fprintf(stderr, "fuzz_particle_csv: dimension %d\n", dim); std::abort();
  }
  // A wrong dimension must be refused as bad input, not crash.
  if (dim != 2) parse_and_roundtrip<2, long double>(text);
  return 0;
}
