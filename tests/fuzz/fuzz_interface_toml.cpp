// libFuzzer target: interface files (verify/suite/src/suite.cpp load_interface_file) and the shapes
// they name (verify/cases/src/interfaces.cpp make_interface -> lib/geometry make_halfspace,
// make_sphere, make_polygon, make_crack, read_vertices_csv, load_mesh). The input is written to
// a scratch directory; an interface built from it is queried once (side, blocks) so that a shape
// accepted in an invalid state shows up.
#include "fuzz_common.hpp"

#include "mfv/verify/cases/interfaces.hpp"
#include "mfv/verify/suite/suite.hpp"

namespace {

template <int Dim>
void build(const mfv::verify::InterfaceSpec& spec) {
  mfv::fuzz::expect_input_error_only([&] {
    const auto shape = mfv::verify::make_interface<Dim>(spec);
    mfv::Vec<Dim, long double> a, b;
    for (int k = 0; k < Dim; ++k) a[k] = 0.25L * (k + 1), b[k] = -0.5L * (k + 1);
    (void)shape->side(a);
    (void)shape->blocks(a, b);
    (void)shape->describe();
  });
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  if (size > 65536) return 0;  // CGAL construction on huge inputs is slow, not interesting
  const auto path = mfv::fuzz::write_scratch("interface.toml", mfv::fuzz::as_text(data, size));
  mfv::verify::InterfaceSpec spec;
  bool loaded = false;
  mfv::fuzz::expect_input_error_only([&] {
    spec = mfv::verify::load_interface_file(path);
    loaded = true;
  });
  if (!loaded) return 0;
  build<1>(spec);
  build<2>(spec);
  build<3>(spec);
  return 0;
}
