// libFuzzer target: polygon vertex CSV files (lib/geometry read_vertices_csv, a path: the input
// is written to a scratch file) and the polygon and crack built from the vertices read
// (make_polygon, make_crack), queried once.
#include "fuzz_common.hpp"

#include "mfv/geometry/interface.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  if (size > 65536) return 0;
  const auto path = mfv::fuzz::write_scratch("vertices.csv", mfv::fuzz::as_text(data, size));
  std::vector<mfv::Vec<2, long double>> vertices;
  bool loaded = false;
  mfv::fuzz::expect_input_error_only([&] {
    vertices = mfv::geometry::read_vertices_csv(path);
    loaded = true;
  });
  if (!loaded) return 0;
  const mfv::Vec<2, long double> a{0.25L, 0.5L}, b{-0.75L, 0.125L};
  mfv::fuzz::expect_input_error_only([&] {
    const auto polygon = mfv::geometry::make_polygon(vertices, path);
    (void)polygon->side(a);
    (void)polygon->blocks(a, b);
    (void)polygon->inside_intervals(a, b);
  });
  mfv::fuzz::expect_input_error_only([&] {
    const auto crack = mfv::geometry::make_crack(vertices, path);
    (void)crack->side(a);
    (void)crack->blocks(a, b);
  });
  return 0;
}
