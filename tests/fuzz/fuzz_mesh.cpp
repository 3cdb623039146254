// libFuzzer target: OFF and STL triangle meshes (lib/geometry load_mesh, a path: the input is
// written to a scratch file whose extension the first byte chooses: .off, .stl or .OFF). A mesh
// accepted is queried once (side, blocks, inside_intervals).
#include "fuzz_common.hpp"

#include "mfv/geometry/interface.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  if (size < 1 || size > 65536) return 0;
  static const char* const kNames[] = {"mesh.off", "mesh.stl", "mesh.OFF", "mesh.STL"};
  const auto path = mfv::fuzz::write_scratch(kNames[data[0] & 3], mfv::fuzz::as_text(data + 1, size - 1));
  mfv::fuzz::expect_input_error_only([&] {
    const auto mesh = mfv::geometry::load_mesh(path);
    const mfv::Vec<3, long double> a{0.25L, 0.5L, 0.125L}, b{-0.75L, 0.125L, 2.0L};
    (void)mesh->side(a);
    (void)mesh->blocks(a, b);
    (void)mesh->inside_intervals(a, b);
  });
  return 0;
}
