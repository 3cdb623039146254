// libFuzzer target: the VTK XML reader (lib/particle_files/src/vtk.cpp) of every command that
// reads particles: the bytes parsed as a .vtu / .vtp file (pugixml, base64, zlib blocks, appended
// data) and the columns made particles under the CSV's rules, in 1, 2 and 3 dimensions.
#include "fuzz_common.hpp"

#include "mfv/particle_files/vtk.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  mfv::fuzz::expect_input_error_only([&] {
    const auto c = mfv::parse_vtk_xml(mfv::fuzz::as_text(data, size), "fuzz.vtu");
    switch (mfv::columns_dimension(c)) {
      case 1: (void)mfv::particles_from_columns<1, long double>(c); break;
      case 2: (void)mfv::particles_from_columns<2, double>(c); break;
      default: (void)mfv::particles_from_columns<3, long double>(c); break;
    }
  });
  return 0;
}
