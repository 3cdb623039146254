// `mfverify bench`: the performance figures of docs/performance.md (rates, threads, scaling, the
// arithmetic and packed bounds, the default suite's wall time), printed, never asserted.
#pragma once

#include <CLI/CLI.hpp>

#include <cstddef>
#include <string>

namespace mfv::cli {

struct BenchArgs {
  std::string sections = "rates,threads,scaling,arithmetic,bound,variable-h,suite";
  std::string schemes = "cspm,rdsph2", dims = "2,3", precision = "double,long-double", kernel = "cubic";
  std::string numbering = "lattice";  ///< "lattice" (x fastest), "reversed" or "shuffled" (mfv::shuffle, seed 2)
  std::size_t n = 100000;
  int repeats = 5, max_threads = 2, suite_repeats = 3;
  double h_over_dx = 1.3;
  std::string particles, h, values;
  bool bound = false;
};
void register_bench(CLI::App& app, BenchArgs& a);
int bench_command(const BenchArgs& a);

}  // namespace mfv::cli
