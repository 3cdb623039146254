// mfverify bench: particle evaluations per second per scheme x dimension x scalar, with and
// without the neighbour search, the search time and the memory per particle (issue 8; one thread,
// the library's own evaluate()). Figures are medians over --repeats runs.
#include "commands.hpp"

#include "mfv/core/error.hpp"
#include "mfv/core/format.hpp"
#include "mfv/neighbors/neighbor_lists.hpp"
#include "mfv/particles/generators.hpp"
#include "mfv/schemes/scheme.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <string>
#include <thread>
#include <vector>

namespace mfv::cli {

namespace {

using Clock = std::chrono::steady_clock;

double seconds_since(Clock::time_point t) { return std::chrono::duration<double>(Clock::now() - t).count(); }

double median(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  const std::size_t n = v.size();
  return n % 2 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]);
}

std::string cpu_model() {
  std::ifstream in("/proc/cpuinfo");
  std::string line;
  while (std::getline(in, line))
    if (line.rfind("model name", 0) == 0) return line.substr(line.find(':') + 2);
  return "unknown CPU";
}

struct Row {
  std::string scheme, scalar;
  int dim = 0;
  std::size_t n = 0;
  double mean_neighbors = 0, t_search = 0, t_eval = 0, bytes = 0;
};

template <int Dim, typename S>
Row bench_one(const std::string& name, std::size_t n_target, int repeats, const std::string& kernel_name, double h_over_dx) {
  const auto scheme = make_scheme<Dim, S>(name);
  const Kernel kernel = Kernel::from_name(kernel_name);
  check_kernel_supports(kernel, scheme->kernel_order(), name);
  const int per_axis = std::max(2, static_cast<int>(std::lround(std::pow(static_cast<double>(n_target), 1.0 / Dim))));
  std::array<int, Dim> counts{};
  counts.fill(per_axis);
  const S dx = S(1) / S(per_axis);
  auto particles = lattice<Dim, S>(counts, dx, Vec<Dim, S>::Zero());
  perturb(particles, S(0.1) * dx, 1);
  auto& f = particles.set_field("f");
  const auto prior = prior_gradient_columns<Dim>("f");
  for (std::size_t j = 0; j < particles.size(); ++j) {
    const auto& x = particles.positions[j];
    S v = 1;
    for (int a = 0; a < Dim; ++a) v *= std::sin(S(2 + a) * x[a] + S(0.3));
    f[j] = v;
  }
  if (scheme->needs_prior_gradient())
    for (int a = 0; a < Dim; ++a) particles.set_field(prior[static_cast<std::size_t>(a)]);  // zeros: the cost is what is measured
  const S h = S(h_over_dx) * dx;
  const S radius = S(kernel.support()) * h;
  Row r;
  r.scheme = name;
  r.scalar = std::is_same_v<S, double> ? "double" : "long double";
  r.dim = Dim;
  r.n = particles.size();
  std::vector<double> ts, te;
  NeighborLists nb;
  const EvaluationRequest req;
  for (int k = 0; k < repeats; ++k) {
    auto t0 = Clock::now();
    nb = find_neighbors<Dim, S>(particles.positions, radius);
    ts.push_back(seconds_since(t0));
    t0 = Clock::now();
    const auto ev = evaluate(*scheme, particles, nb, kernel, h, req, default_cond_max<S>());
    te.push_back(seconds_since(t0));
    if (ev.n_not_ok() > 0 && k == 0)
      std::fprintf(stderr, "bench: %s %dD: %zu particles not evaluated\n", name.c_str(), Dim, ev.n_not_ok());
  }
  r.t_search = median(ts);
  r.t_eval = median(te);
  r.mean_neighbors = static_cast<double>(nb.indices.size()) / static_cast<double>(r.n);
  const double n_out = static_cast<double>(scheme->outputs().size());
  // particle data (position, volume, side, field) + neighbour lists + outputs and diagnostics
  r.bytes = static_cast<double>(sizeof(Vec<Dim, S>) + 2 * sizeof(S) + sizeof(int)) +
            static_cast<double>(sizeof(std::size_t)) + r.mean_neighbors * static_cast<double>(sizeof(Index)) +
            n_out * static_cast<double>(sizeof(S)) + static_cast<double>(sizeof(Diagnostics<S>));
  return r;
}

template <typename S>
Row bench_dim(int dim, const std::string& name, std::size_t n, int repeats, const std::string& kernel, double h_over_dx) {
  switch (dim) {
    case 1: return bench_one<1, S>(name, n, repeats, kernel, h_over_dx);
    case 2: return bench_one<2, S>(name, n, repeats, kernel, h_over_dx);
    case 3: return bench_one<3, S>(name, n, repeats, kernel, h_over_dx);
    default: throw InputError("--dims: " + std::to_string(dim) + " is not 1, 2 or 3");
  }
}

}  // namespace

void register_bench(CLI::App& app, BenchOptions& o) {
  auto* cmd = app.add_subcommand("bench", "Evaluation rates per scheme, dimension and scalar (medians; one thread)");
  cmd->footer(
      "For each scheme x dimension x scalar: a perturbed lattice of about --n particles (0.1 dx,\n"
      "seed 1), h = --h-over-dx dx, the neighbour search and the evaluation of every particle by the\n"
      "library's evaluate(), each timed --repeats times; prints the medians as particles per second\n"
      "with and without the search, the search time, mean neighbours and bytes per particle.\n"
      "Figures, not a test: this machine is noisy, compare ratios measured in one run.");
  cmd->add_option("--schemes", o.schemes, "comma-separated scheme names")->capture_default_str();
  cmd->add_option("--dims", o.dims, "comma-separated dimensions")->capture_default_str();
  cmd->add_option("--precision", o.precision, "comma-separated: double, long-double")->capture_default_str();
  cmd->add_option("--n", o.n, "particles per configuration (rounded to a lattice)")->capture_default_str();
  cmd->add_option("--repeats", o.repeats, "timed repeats (median)")->capture_default_str();
  cmd->add_option("--kernel", o.kernel, "kernel")->capture_default_str();
  cmd->add_option("--h-over-dx", o.h_over_dx, "smoothing length in lattice spacings")->capture_default_str();
}

int run_bench(const BenchOptions& o) {
  if (o.repeats < 1) throw InputError("--repeats must be at least 1");
  if (o.n < 8) throw InputError("--n must be at least 8");
  if (!(o.h_over_dx > 0)) throw InputError("--h-over-dx must be positive");
  std::printf("machine: %u hardware threads, %s; one thread; medians of %d repeats; kernel %s, h = %g dx\n",
              std::thread::hardware_concurrency(), cpu_model().c_str(), o.repeats, o.kernel.c_str(), o.h_over_dx);
  std::printf("%-8s %-3s %-12s %9s %6s %12s %14s %14s %10s\n", "scheme", "dim", "scalar", "particles", "nbrs", "search [s]",
              "eval [1/s]", "eval+search", "bytes/p");
  for (const auto& name : split_commas(o.schemes))
    for (const auto& d : split_commas(o.dims))
      for (const auto& p : split_commas(o.precision)) {
        const auto dim = parse_integer(d);
        if (!dim) throw InputError("--dims: '" + d + "' is not an integer");
        Row r;
        if (p == "double") r = bench_dim<double>(static_cast<int>(*dim), name, o.n, o.repeats, o.kernel, o.h_over_dx);
        else if (p == "long-double") r = bench_dim<long double>(static_cast<int>(*dim), name, o.n, o.repeats, o.kernel, o.h_over_dx);
        else throw InputError("--precision: '" + p + "' is not double or long-double");
        const double n = static_cast<double>(r.n);
        std::printf("%-8s %-3d %-12s %9zu %6.1f %12.4f %14.4g %14.4g %10.0f\n", r.scheme.c_str(), r.dim, r.scalar.c_str(), r.n,
                    r.mean_neighbors, r.t_search, n / r.t_eval, n / (r.t_eval + r.t_search), r.bytes);
        std::fflush(stdout);
      }
  return exit_code::ok;
}

}  // namespace mfv::cli
