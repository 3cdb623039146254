// Cost of one point's full moment set by adaptive quadrature: the continuous rsph2 (second
// order, 2D: the 6 x 6 moment matrix over each side plus the right-hand sides) at a point near a
// free boundary, requested 1e-12 relative. Goal: under 10 ms.
#include "mfv/quadrature/continuous.hpp"

#include <benchmark/benchmark.h>

namespace {

namespace q = mfv::quadrature;

void moment_set(benchmark::State& state, double x0, double y0, double relative) {
  const auto kernel = mfv::Kernel::from_name("cubic");
  const q::Domain<2> box{mfv::Vec<2, double>(0, 0), mfv::Vec<2, double>(1, 1), nullptr};
  const q::Field<2> f{[](const mfv::Vec<2, double>& y, int) { return 1 + y[0] * y[1]; },
                      [](const mfv::Vec<2, double>& y, int) { return mfv::Vec<2, double>(y[1], y[0]); }};
  std::size_t rays = 0;
  int status = 0;
  for (auto _ : state) {
    const auto r = q::continuous_evaluate<2>("rsph2", kernel, 0.1, box, mfv::Vec<2, double>(x0, y0), f, {relative, 1e-14});
    benchmark::DoNotOptimize(r.values.data());
    rays = r.report.rays;
    status = r.report.status;
  }
  state.counters["rays"] = static_cast<double>(rays);
  state.counters["gsl_status"] = status;
}

}  // namespace

BENCHMARK_CAPTURE(moment_set, boundary_1e12, 0.05, 0.5, 1e-12)->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(moment_set, corner_1e12, 0.05, 0.07, 1e-12)->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(moment_set, interior_1e12, 0.5, 0.5, 1e-12)->Unit(benchmark::kMillisecond);

BENCHMARK_MAIN();
