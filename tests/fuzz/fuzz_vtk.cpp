// libFuzzer target: the VTK XML reader (lib/particle_files/src/vtk.cpp) of every command that
// reads particles: the bytes parsed as a .vtu / .vtp file (pugixml, base64, zlib blocks, appended
// data) and the columns made particles under the CSV's rules, in 1, 2 and 3 dimensions.
#include "fuzz_columns.hpp"
#include "fuzz_common.hpp"

#include "mfv/particle_files/vtk.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  mfv::fuzz::expect_input_error_only([&] {
    mfv::fuzz::particles_of(mfv::parse_vtk_xml(mfv::fuzz::as_text(data, size), "fuzz.vtu"));
  });
  return 0;
}
