// mfverify bench: the performance figures of docs/performance.md.
//
// Sections (--sections, all by default):
//   rates       particle evaluations per second per engine x scheme x dimension x scalar, with
//               and without the neighbour search; search time; bytes per particle
//   threads     one thread against --max-threads threads: speed-up and whether the output bits
//               are identical (a hash of every value and diagnostic)
//   scaling     cost against N from 1e4 to 1e6 particles in 2D and 3D (batch cspm, double,
//               search included) and the fitted exponent of t ~ N^p
//   arithmetic  rdsph2 in 3D, long double: operations per particle counted from the algorithm,
//               the machine's long double multiply-add rate measured, the rate that arithmetic
//               allows and the measured rate
//   bound       batch cspm (2D, 3D) against its own arithmetic on neighbours only (packed
//               neighbour data, no candidate selection): the rate no candidate selection can beat
//   variable-h  per-particle h on graded sets: the variable-radius search per mode against the
//               uniform search at the median h, and cspm's evaluation per mode
//   suite       wall time of the default suite (`mfverify run --quiet`, a child process)
// With --particles FILE only the batch cspm on that file is timed (the PySPH comparison,
// bench/pysph_compare.py; --bound adds the packed cspm), and --values OUT writes its double gradient.
// Figures are medians over --repeats runs. Figures, not tests: compare ratios from one run.
#include "mfv/bench/bench_command.hpp"

#include "mfv/cli/options.hpp"

#include "mfv/core/error.hpp"
#include "mfv/core/file.hpp"
#include "mfv/core/format.hpp"
#include "mfv/neighbors/neighbor_lists.hpp"
#include "mfv/particles/csv.hpp"
#include "mfv/particles/generators.hpp"
#include "mfv/batch/batch.hpp"
#include "mfv/schemes/scheme.hpp"

#include <fmt/format.h>
#include <fmt/ranges.h>
#include <omp.h>
#include <unistd.h>

#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <functional>
#include <limits>
#include <numeric>
#include <optional>
#include <string>
#include <string_view>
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

/// Median wall time of f over repeats calls (at least one).
double time_median(int repeats, const std::function<void()>& f) {
  std::vector<double> t;
  for (int k = 0; k < std::max(1, repeats); ++k) {
    const auto t0 = Clock::now();
    f();
    t.push_back(seconds_since(t0));
  }
  return median(t);
}

/// The CPU as /proc/cpuinfo names it, with family and model (a VM may show only "AMD EPYC")
/// and the widest vector extension it reports, and the batch loops' double lanes of this build:
/// the batch evaluators' speed depends on both.
std::string cpu_model() {
  std::ifstream in("/proc/cpuinfo");
  std::string line, name = "unknown CPU", family, model, flags;
  const auto value = [&] {  // the text after ':' without leading blanks ("" when there is none)
    const auto colon = line.find(':');
    const auto start = colon == std::string::npos ? std::string::npos : line.find_first_not_of(" \t", colon + 1);
    return start == std::string::npos ? std::string() : line.substr(start);
  };
  while (std::getline(in, line) && flags.empty()) {
    if (line.rfind("model name", 0) == 0) name = value();
    else if (line.rfind("cpu family", 0) == 0) family = value();
    else if (line.rfind("model", 0) == 0 && model.empty()) model = value();
    else if (line.rfind("flags", 0) == 0) flags = " " + value() + " ";
  }
  const auto has = [&](const char* f) { return flags.find(std::string(" ") + f + " ") != std::string::npos; };
  std::string out = name;
  if (!family.empty()) out += " (family " + family + ", model " + model + ")";
  if (!flags.empty())  // no flags line: say nothing about vectors
    out += std::string(", ") + (has("avx512f") ? "AVX-512" : has("avx2") ? "AVX2" : has("avx") ? "AVX" : "no AVX");
  return out + "; batch built with " + std::to_string(batch_lanes<double>) + " double lanes";
}

/// FNV-1a over the bytes of every value and diagnostic (long double: its 80 significant bits).
template <int Dim, typename S>
std::uint64_t hash_of(const Evaluation<Dim, S>& ev) {
  std::uint64_t h = 1469598103934665603ULL;
  const auto mix = [&](const void* p, std::size_t n) {
    const auto* b = static_cast<const unsigned char*>(p);
    for (std::size_t k = 0; k < n; ++k) h = (h ^ b[k]) * 1099511628211ULL;
  };
  const std::size_t value_bytes = std::is_same_v<S, long double> ? 10 : sizeof(S);
  for (const S v : ev.values) mix(&v, value_bytes);
  for (const auto& d : ev.diagnostics) {
    mix(&d.cond, value_bytes);
    mix(&d.n_neighbors, sizeof d.n_neighbors);
    mix(&d.n_same_side, sizeof d.n_same_side);
    mix(&d.status, sizeof d.status);
    mix(&d.n_unknowns, sizeof d.n_unknowns);
    mix(&d.n_used, sizeof d.n_used);
  }
  return h;
}

/// A perturbed lattice of about n particles in the unit box (0.1 dx, seed 1) with a smooth
/// field f and zero prior-gradient columns; numbered as the lattice (x fastest), with numbering
/// "reversed" renumbered with the last axis fastest (y in 2D, z in 3D: numpy's mgrid order, as
/// bench/pysph_compare.py numbers its lattice), with "shuffled" at random (mfv::shuffle, seed 2).
/// The perturbation comes first: the same particles under every numbering.
template <int Dim, typename S>
ParticleSet<Dim, S> bench_particles(std::size_t n, S& dx, const std::string& numbering) {
  const int per_axis = std::max(2, static_cast<int>(std::lround(std::pow(static_cast<double>(n), 1.0 / Dim))));
  std::array<int, Dim> counts{};
  counts.fill(per_axis);
  dx = S(1) / S(per_axis);
  auto particles = lattice<Dim, S>(counts, dx, Vec<Dim, S>::Zero());
  perturb(particles, S(0.1) * dx, 1);
  auto& f = particles.set_field("f");
  for (std::size_t j = 0; j < particles.size(); ++j) {
    const auto& x = particles.positions[j];
    S v = 1;
    for (int a = 0; a < Dim; ++a) v *= std::sin(S(2 + a) * x[a] + S(0.3));
    f[j] = v;
  }
  for (const auto& column : prior_gradient_columns<Dim>("f")) particles.set_field(column);  // zeros: cost only
  if (numbering == "shuffled") shuffle(particles, 2);
  if (numbering == "reversed") {
    // New particle k is the lattice point whose indices are k's digits in base per_axis, the
    // last axis the least significant; the lattice's own number has the first axis the least
    // significant: k's Dim digits reversed.
    const auto m = static_cast<std::size_t>(per_axis);
    std::vector<std::size_t> perm(particles.size());
    for (std::size_t k = 0; k < perm.size(); ++k) {
      std::size_t rest = k, old = 0;
      for (int a = 0; a < Dim; ++a, rest /= m) old = old * m + rest % m;
      perm[k] = old;
    }
    renumber(particles, std::span<const std::size_t>(perm), "renumbered with the last axis fastest");
  }
  return particles;
}

struct Rate {
  std::string engine, scheme, scalar;
  int dim = 0, threads = 1;
  std::size_t n = 0;
  double neighbors = 0, t_search = 0, t_eval = 0, bytes = 0;
  std::uint64_t hash = 0;
};

template <typename T, typename A>
double capacity_bytes(const std::vector<T, A>& v) {
  return static_cast<double>(v.capacity() * sizeof(T));
}

/// The library's generic evaluate() (stencils + scheme objects) on neighbour lists.
template <int Dim, typename S>
Rate rate_generic(const std::string& name, const ParticleSet<Dim, S>& particles, const Kernel& kernel, S h, int repeats,
                  int threads) {
  const auto scheme = make_scheme<Dim, S>(name);
  check_kernel_supports(kernel, scheme->kernel_order(), name);
  omp_set_num_threads(threads);
  Rate r{"generic", name, std::string(scalar_name<S>()), Dim, threads, particles.size()};
  NeighborLists nb;
  r.t_search = time_median(repeats, [&] { nb = find_neighbors<Dim, S>(particles.positions, S(kernel.support()) * h); });
  Evaluation<Dim, S> ev;
  r.t_eval = time_median(repeats, [&] { ev = evaluate(*scheme, particles, nb, kernel, h, EvaluationRequest{}, default_cond_max<S>()); });
  if (ev.n_not_ok() > 0) std::fprintf(stderr, "bench: %s %dD: %zu particles not evaluated\n", name.c_str(), Dim, ev.n_not_ok());
  r.neighbors = static_cast<double>(nb.indices.size()) / static_cast<double>(r.n);
  const double n = static_cast<double>(r.n);
  r.bytes = (static_cast<double>(particles.size() * (sizeof(Vec<Dim, S>) + sizeof(S) + sizeof(int) + sizeof(S))) +
             capacity_bytes(nb.offsets) + capacity_bytes(nb.indices) + capacity_bytes(ev.values) +
             capacity_bytes(ev.diagnostics) + capacity_bytes(ev.targets)) / n;
  r.hash = hash_of(ev);
  return r;
}

/// The batch evaluator: the grid build is the search.
template <int Dim, typename S>
Rate rate_batch(const std::string& name, const ParticleSet<Dim, S>& particles, const Kernel& kernel, S h, int repeats,
                int threads, Evaluation<Dim, S>* keep = nullptr) {
  omp_set_num_threads(threads);
  Rate r{"batch", name, std::string(scalar_name<S>()), Dim, threads, particles.size()};
  const S radius = S(kernel.support()) * h;
  // As in a time-stepping loop: the grid is rebuilt and the outputs overwritten in place (the
  // first build and evaluation, which allocate, are not timed).
  std::optional<BatchGrid<Dim, S>> grid;
  grid.emplace(particles, radius);
  r.t_search = time_median(repeats, [&] { grid->rebuild(particles, radius); });
  const auto& f = particles.field("f");
  Evaluation<Dim, S> ev;
  evaluate_batch<Dim, S>(name, *grid, f, kernel, h, default_cond_max<S>(), ev, threads);
  r.t_eval = time_median(repeats, [&] { evaluate_batch<Dim, S>(name, *grid, f, kernel, h, default_cond_max<S>(), ev, threads); });
  if (ev.n_not_ok() > 0) std::fprintf(stderr, "bench: %s %dD: %zu particles not evaluated\n", name.c_str(), Dim, ev.n_not_ok());
  double sum = 0;
  for (const auto& d : ev.diagnostics) sum += d.n_neighbors;
  const double n = static_cast<double>(r.n);
  r.neighbors = sum / n;
  r.bytes = (static_cast<double>(particles.size() * (sizeof(Vec<Dim, S>) + sizeof(S) + sizeof(int) + sizeof(S))) +
             grid->memory_bytes() + static_cast<double>(sizeof(S)) * n + capacity_bytes(ev.values) +
             capacity_bytes(ev.diagnostics) + capacity_bytes(ev.targets)) / n;
  r.hash = hash_of(ev);
  if (keep) *keep = std::move(ev);
  return r;
}

void print_rate_header() {
  std::printf("%-8s %-8s %-3s %-12s %3s %9s %6s %11s %13s %13s %8s\n", "engine", "scheme", "dim", "scalar", "thr", "particles",
              "nbrs", "search [s]", "eval [1/s]", "eval+search", "bytes/p");
}

void print_rate(const Rate& r) {
  const double n = static_cast<double>(r.n);
  std::printf("%-8s %-8s %-3d %-12s %3d %9zu %6.1f %11.4f %13.4g %13.4g %8.0f\n", r.engine.c_str(), r.scheme.c_str(), r.dim,
              r.scalar.c_str(), r.threads, r.n, r.neighbors, r.t_search, n / r.t_eval, n / (r.t_eval + r.t_search), r.bytes);
  std::fflush(stdout);
}

template <int Dim, typename S>
std::vector<Rate> rates_for(const std::string& name, const BenchArgs& o, int threads) {
  S dx;
  const auto particles = bench_particles<Dim, S>(o.n, dx, o.numbering);
  const Kernel kernel = Kernel::from_name(o.kernel);
  const S h = S(o.h_over_dx) * dx;
  std::vector<Rate> out;
  out.push_back(rate_generic<Dim, S>(name, particles, kernel, h, o.repeats, threads));
  if (batch_supports(name)) out.push_back(rate_batch<Dim, S>(name, particles, kernel, h, o.repeats, threads));
  return out;
}

template <typename S>
std::vector<Rate> rates_dim(int dim, const std::string& name, const BenchArgs& o, int threads) {
  switch (dim) {
    case 1: return rates_for<1, S>(name, o, threads);
    case 2: return rates_for<2, S>(name, o, threads);
    case 3: return rates_for<3, S>(name, o, threads);
    default: throw InputError("--dims: " + std::to_string(dim) + " is not 1, 2 or 3");
  }
}

std::vector<Rate> rates(const std::string& name, int dim, const std::string& precision, const BenchArgs& o, int threads) {
  if (precision == "double") return rates_dim<double>(dim, name, o, threads);
  if (precision == "long-double") return rates_dim<long double>(dim, name, o, threads);
  throw InputError("--precision: '" + precision + "' is not double or long-double");
}

std::vector<int> parse_dims(const std::string& text) {
  std::vector<int> dims;
  for (const auto& d : split_commas(text)) {
    const auto v = parse_integer(d);
    if (!v || *v < 1 || *v > 3) throw InputError("--dims: '" + d + "' is not 1, 2 or 3");
    dims.push_back(static_cast<int>(*v));
  }
  return dims;
}

void section_rates(const BenchArgs& o) {
  std::printf("\n== rates: one thread, about %zu particles, medians of %d ==\n", o.n, o.repeats);
  print_rate_header();
  for (const auto& name : split_commas(o.schemes))
    for (const int d : parse_dims(o.dims))
      for (const auto& p : split_commas(o.precision))
        for (const auto& r : rates(name, d, p, o, 1)) print_rate(r);
}

void section_threads(const BenchArgs& o) {
  const int t = o.max_threads;
  std::printf("\n== threads: 1 against %d, same input; bits compared by a hash of every value and diagnostic ==\n", t);
  std::printf("%-8s %-8s %-3s %-12s %14s %14s %9s %9s %9s %s\n", "engine", "scheme", "dim", "scalar", "1 thr [1/s]",
              "N thr [1/s]", "speed-up", "search", "eval", "bits");
  struct Item {
    std::string scheme, precision;
    int dim;
  };
  for (const Item& it : {Item{"cspm", "double", 2}, Item{"cspm", "long-double", 2}, Item{"rdsph2", "long-double", 3}}) {
    // One thread and t threads alternately, three times (the machine drifts): the rates are
    // medians, the speed-up the median of the three pairs' ratios (each pair measured back to
    // back, so a drift between pairs does not enter it).
    std::vector<std::vector<double>> r1, rn, search, eval;  // search, eval: the parts' speed-ups
    std::vector<Rate> one, many;
    for (int k = 0; k < 3; ++k) {
      one = rates(it.scheme, it.dim, it.precision, o, 1);
      many = rates(it.scheme, it.dim, it.precision, o, t);
      r1.resize(one.size());
      rn.resize(one.size());
      search.resize(one.size());
      eval.resize(one.size());
      for (std::size_t e = 0; e < one.size(); ++e) {
        const double n = static_cast<double>(one[e].n);
        r1[e].push_back(n / (one[e].t_eval + one[e].t_search));
        rn[e].push_back(n / (many[e].t_eval + many[e].t_search));
        search[e].push_back(one[e].t_search / many[e].t_search);
        eval[e].push_back(one[e].t_eval / many[e].t_eval);
        if (one[e].hash != many[e].hash) one[e].hash = ~many[e].hash;  // any difference sticks
      }
    }
    for (std::size_t e = 0; e < one.size(); ++e) {
      const double a = median(r1[e]), b = median(rn[e]);
      std::vector<double> pairs(r1[e].size());
      for (std::size_t k = 0; k < pairs.size(); ++k) pairs[k] = rn[e][k] / r1[e][k];
      std::printf("%-8s %-8s %-3d %-12s %14.4g %14.4g %9.2f %9.2f %9.2f %s\n", one[e].engine.c_str(), it.scheme.c_str(),
                  it.dim, one[e].scalar.c_str(), a, b, median(pairs), median(search[e]), median(eval[e]),
                  one[e].hash == many[e].hash ? "identical" : "DIFFERENT");
      std::fflush(stdout);
    }
  }
  omp_set_num_threads(1);
}

template <int Dim>
void scaling_dim(const BenchArgs& o) {
  const Kernel kernel = Kernel::from_name(o.kernel);
  std::vector<double> log_n, log_t;
  for (const double target : {1e4, 3e4, 1e5, 3e5, 1e6}) {
    double dx;
    const auto particles = bench_particles<Dim, double>(static_cast<std::size_t>(target), dx, o.numbering);
    const double h = o.h_over_dx * dx;
    const std::size_t n = particles.size();
    // Enough calls per measurement that each lasts at least ~0.2 s (timer and noise).
    const int inner = std::max(1, static_cast<int>(2e6 / static_cast<double>(n)));
    const auto& f = particles.field("f");
    const double radius = double(kernel.support()) * h;
    BatchGrid<Dim, double> grid(particles, radius);
    Evaluation<Dim, double> ev;
    evaluate_batch<Dim, double>("cspm", grid, f, kernel, h, default_cond_max<double>(), ev, 1);
    const double t = time_median(o.repeats, [&] {
      for (int k = 0; k < inner; ++k) {
        grid.rebuild(particles, radius);
        evaluate_batch<Dim, double>("cspm", grid, f, kernel, h, default_cond_max<double>(), ev, 1);
      }
    }) / inner;
    std::printf("%-3d %10zu %12.5f %14.4g %12.2f\n", Dim, n, t, static_cast<double>(n) / t, 1e9 * t / static_cast<double>(n));
    std::fflush(stdout);
    log_n.push_back(std::log(static_cast<double>(n)));
    log_t.push_back(std::log(t));
  }
  const double mn = std::accumulate(log_n.begin(), log_n.end(), 0.0) / static_cast<double>(log_n.size());
  const double mt = std::accumulate(log_t.begin(), log_t.end(), 0.0) / static_cast<double>(log_t.size());
  double sxy = 0, sxx = 0;
  for (std::size_t k = 0; k < log_n.size(); ++k) {
    sxy += (log_n[k] - mn) * (log_t[k] - mt);
    sxx += (log_n[k] - mn) * (log_n[k] - mn);
  }
  std::printf("%dD: fitted exponent of t ~ N^p: p = %.3f (goal 1.00 +- 0.05)\n", Dim, sxy / sxx);
}

void section_scaling(const BenchArgs& o) {
  std::printf("\n== scaling: batch cspm, double, one thread, neighbour search included ==\n");
  std::printf("%-3s %10s %12s %14s %12s\n", "dim", "particles", "time [s]", "rate [1/s]", "ns/particle");
  omp_set_num_threads(1);
  scaling_dim<2>(o);
  scaling_dim<3>(o);
}

/// The machine's long double multiply-add rate with 80-bit operands from L1, in the shape of
/// the moment engine's product (lib/schemes/src/moment_engine.cpp, `product`): a 2 x 2 block of
/// dot products, four sums and four operands in x87's eight registers, one load per
/// multiply-add (no larger block fits). The rate of the moment assembly's largest part, not an
/// upper bound of a whole evaluation (the kernel derivatives run in registers).
double long_double_madd_rate_l1() {
  constexpr std::size_t n = 256;
  std::vector<long double> x(2 * n), y(2 * n);
  for (std::size_t k = 0; k < x.size(); ++k) x[k] = 1 + 1e-3L * static_cast<long double>(k % 17);
  for (std::size_t k = 0; k < y.size(); ++k) y[k] = 1 - 1e-3L * static_cast<long double>(k % 13);
  const long rounds = 40'000;
  long double sink = 0;
  const double t = time_median(5, [&] {
    for (long r = 0; r < rounds; ++r) {
      long double c00 = 0, c01 = 0, c10 = 0, c11 = 0;
      const long double *x0 = x.data(), *x1 = x0 + n, *y0 = y.data(), *y1 = y0 + n;
      for (std::size_t k = 0; k < n; ++k) {
        const long double a0 = x0[k], a1 = x1[k], b0 = y0[k], b1 = y1[k];
        c00 += a0 * b0;
        c01 += a0 * b1;
        c10 += a1 * b0;
        c11 += a1 * b1;
      }
      sink += c00 + c01 + c10 + c11;
    }
  });
  if (!std::isfinite(static_cast<double>(sink))) std::abort();
  return static_cast<double>(rounds) * 4.0 * static_cast<double>(n) / t;
}

/// The machine's long double rate with every operand in a register: per step one multiply
/// (t = p a, the only dependency chain) and four multiply-adds into independent sums, 5
/// operations counted as in the operation count (a lone multiply counts as one). Seven values,
/// within x87's eight registers; the multiplies (one per cycle) bound it, not a latency. The upper bound of the arithmetic section: no evaluation can do its counted
/// operations faster than the machine does them with no memory operand at all.
double long_double_madd_rate_registers() {
  const long steps = 20'000'000;
  const long double a = 1 - 0x1p-30L;  // p stays near 1 (no underflow, no overflow)
  long double sink = 0;
  const double t = time_median(5, [&] {
    long double p = 1, s0 = 0, s1 = 0, s2 = 0, s3 = 0;
    for (long k = 0; k < steps; ++k) {
      const long double q = p * a;
      s0 += q * q;
      s1 += q * p;
      s2 += p * p;
      s3 += q * a;
      p = q;
    }
    sink += s0 + s1 + s2 + s3 + p;
  });
  if (!std::isfinite(static_cast<double>(sink))) std::abort();
  return 5.0 * static_cast<double>(steps) / t;
}

void section_arithmetic(const BenchArgs& o) {
  std::printf("\n== arithmetic: rdsph2, 3D, long double, generic engine, one thread ==\n");
  const auto r = rates("rdsph2", 3, "long-double", o, 1).front();
  // Multiply-adds per particle (m = 10 unknowns, nn neighbours), counted from the algorithm;
  // a lone add, multiply, divide or square root counts as one:
  //   per neighbour: kernel derivatives to order 2 (~30), monomials (m), P = V psi (m), the
  //     moment matrix M += P m^T (m^2), the right-hand side (m)
  //   per particle: LU with full pivoting (m^3 / 3), the explicit inverse for the condition
  //     number (m^3), the solve (m^2), the two 1-norms and the unscaling (2 m^2)
  const double m = 10, nn = r.neighbors;
  const double per_neighbor = 30 + 3 * m + m * m;
  const double ops = nn * per_neighbor + m * m * m / 3 + m * m * m + 3 * m * m;
  // The machine rates and the evaluation alternately, three times: medians of each.
  std::vector<double> regs{long_double_madd_rate_registers()}, l1{long_double_madd_rate_l1()},
      evals{static_cast<double>(r.n) / r.t_eval};
  for (int k = 0; k < 2; ++k) {
    const auto again = rates("rdsph2", 3, "long-double", o, 1).front();
    evals.push_back(static_cast<double>(again.n) / again.t_eval);
    regs.push_back(long_double_madd_rate_registers());
    l1.push_back(long_double_madd_rate_l1());
  }
  const double reg = median(regs), dot = median(l1);
  const double measured = median(evals);
  // Two bounds. Registers: every counted operation at the register rate, the machine's long
  // double throughput (an upper bound of any evaluation). Operands: the moment product (nn m^2
  // of the operations) at the L1-operand rate - x87's eight registers hold no block larger than
  // 2 x 2, so it needs one 80-bit load per multiply-add - and the rest at the register rate.
  const double product_ops = nn * m * m;
  const double bound = reg / ops;
  const double operand_bound = 1 / (product_ops / dot + (ops - product_ops) / reg);
  std::printf("%zu particles, %.1f neighbours each, 10 unknowns: %.0f multiply-adds per particle (%.0f per neighbour, %.0f of\n"
              "them the moment product)\n", r.n, nn, ops, per_neighbor, m * m);
  std::printf("machine: %.4g long double multiply-adds per second with every operand in a register\n", reg);
  std::printf("machine: %.4g long double multiply-adds per second with 80-bit operands from L1 (2 x 2 blocks of dot products, the\n"
              "         moment product's shape: one load per multiply-add)\n", dot);
  std::printf("measured %.4g particles/s (evaluation, search excluded)\n", measured);
  std::printf("register bound %.4g particles/s: %.2f of it (goal >= 0.5)\n", bound, measured / bound);
  std::printf("operand bound %.4g particles/s (the product at the L1-operand rate, the rest in registers): %.2f of it (goal >= 0.5)\n",
              operand_bound, measured / operand_bound);
}

std::string self_path() {
  char buffer[4096];
  const ssize_t k = readlink("/proc/self/exe", buffer, sizeof buffer - 1);
  if (k <= 0) throw InputError("bench: cannot find the mfverify executable (/proc/self/exe)");
  buffer[k] = '\0';
  return buffer;
}

/// The batch cspm's arithmetic on neighbours only (PackedNeighbors, mfv/batch/packed.hpp): a
/// block of targets spread over the set, as many as fit in about 192 KiB
/// (the data stay in L2 while the block is evaluated again and again, as the batch loop's
/// candidates stay in L1 and L2), evaluated n / block times per repeat. `batch` is the batch
/// evaluation of the same particles, to check that both compute the same values.
struct Packed {
  std::size_t block = 0;
  double rate = 0, with_search = 0, lanes = 0, neighbors = 0, max_diff = 0, scale = 0;
};

/// `r` is the batch's rate on the same particles (its search time is added to the packed rate)
/// and `batch` its evaluation: the block is sized by its mean neighbour count, and the packed
/// values are compared with it.
template <int Dim, typename S>
Packed packed_rate(const ParticleSet<Dim, S>& particles, const Kernel& kernel, S h, int repeats, const Rate& r,
                   const Evaluation<Dim, S>& batch) {
  omp_set_num_threads(1);
  const S radius = S(kernel.support()) * h;
  const std::size_t n = particles.size();
  double mean = 0;
  for (const auto& d : batch.diagnostics) mean += d.n_neighbors;
  mean /= static_cast<double>(n);
  constexpr double lanes = batch_lanes<S>;
  const double per_target = std::ceil(mean / lanes) * lanes * (Dim + 2) * sizeof(S);
  Packed out;
  out.block = std::clamp<std::size_t>(static_cast<std::size_t>(196608 / per_target), 1, n);
  std::vector<Index> block(out.block);
  // One target in each of `block` equal stretches of the set, at a scrambled place in it (a fixed
  // stride would alias with the rows of a lattice): boundaries get their share.
  const std::size_t stride = n / out.block;
  for (std::size_t k = 0; k < out.block; ++k)
    block[k] = static_cast<Index>(k * stride + (k * 2654435761ULL) % stride);
  const auto lists = find_neighbors_of<Dim, S>(particles.positions, radius, block);
  const auto packed = pack_neighbors<Dim, S>(particles, lists, radius, block, particles.field("f"));
  Evaluation<Dim, S> ev;
  evaluate_packed<Dim, S>(packed, kernel, h, default_cond_max<S>(), ev, 1);
  const std::size_t passes = std::max<std::size_t>(1, n / out.block);
  const double t = time_median(repeats, [&] {
    for (std::size_t k = 0; k < passes; ++k) evaluate_packed<Dim, S>(packed, kernel, h, default_cond_max<S>(), ev, 1);
  });
  out.rate = static_cast<double>(passes * out.block) / t;
  out.with_search = 1 / (1 / out.rate + r.t_search / static_cast<double>(r.n));
  out.lanes = static_cast<double>(packed.offsets.back()) / static_cast<double>(out.block);
  for (std::size_t k = 0; k < out.block; ++k) {
    out.neighbors += ev.diagnostics[k].n_neighbors;
    if (ev.diagnostics[k].status != batch.diagnostics[block[k]].status ||
        ev.diagnostics[k].n_neighbors != batch.diagnostics[block[k]].n_neighbors)
      out.max_diff = std::numeric_limits<double>::infinity();  // not the same operator: say so
    for (std::size_t c = 0; c < ev.outputs.size(); ++c) {
      const S b = batch.value(block[k], c);  // the difference in S: long double's last bits count
      out.max_diff = std::max(out.max_diff, static_cast<double>(std::fabs(ev.value(k, c) - b)));
      out.scale = std::max(out.scale, static_cast<double>(std::fabs(b)));
    }
  }
  out.neighbors /= static_cast<double>(out.block);
  return out;
}

void print_packed_header() {
  std::printf("%-3s %-12s %13s %6s %13s %7s %8s %12s %13s %10s\n", "dim", "scalar", "batch [1/s]", "nbrs", "packed [1/s]",
              "lanes", "block", "batch/packed", "packed+search", "agreement");
}

void print_packed(const Rate& r, const Packed& p) {
  const double batch_rate = static_cast<double>(r.n) / r.t_eval;
  std::printf("%-3d %-12s %13.4g %6.1f %13.4g %7.1f %8zu %12.2f %13.4g %10.2g\n", r.dim, r.scalar.c_str(), batch_rate,
              p.neighbors, p.rate, p.lanes, p.block, batch_rate / p.rate, p.with_search, p.max_diff / p.scale);
  std::fflush(stdout);
}

/// One dimension and scalar of the bound section.
template <int Dim, typename S>
void bound_for(const BenchArgs& o) {
  S dx;
  const auto particles = bench_particles<Dim, S>(o.n, dx, o.numbering);
  const Kernel kernel = Kernel::from_name(o.kernel);
  const S h = S(o.h_over_dx) * dx;
  Evaluation<Dim, S> ev;
  const Rate r = rate_batch<Dim, S>("cspm", particles, kernel, h, o.repeats, 1, &ev);
  print_packed(r, packed_rate<Dim, S>(particles, kernel, h, o.repeats, r, ev));
}

void section_bound(const BenchArgs& o) {
  std::printf("\n== bound: batch cspm against its own arithmetic on neighbours only (packed), one thread ==\n");
  std::printf("packed: each target's neighbours stored contiguously (x_j - x_i, V_j, f_j), padded to the lanes;\n"
              "the same kernel, sums and solve with no candidate selection (no windows, no distance test);\n"
              "packed+search: the packed rate with the batch grid build added; agreement: max |packed - batch| / max |batch|\n");
  print_packed_header();
  for (const auto& p : split_commas(o.precision))
    for (const int dim : parse_dims(o.dims)) {
      if (dim == 1) continue;
      if (p == "double") dim == 2 ? bound_for<2, double>(o) : bound_for<3, double>(o);
      else if (p == "long-double") dim == 2 ? bound_for<2, long double>(o) : bound_for<3, long double>(o);
      else throw InputError("--precision: '" + p + "' is not double or long-double");
    }
}

void section_suite(const BenchArgs& o) {
  std::printf("\n== suite: `mfverify run --quiet` (the default suite), wall time, all threads ==\n");
  const std::string command = "'" + self_path() + "' run --quiet > /dev/null";
  std::vector<double> times;
  for (int k = 0; k < o.suite_repeats; ++k) {
    const auto t0 = Clock::now();
    const int status = std::system(command.c_str());
    times.push_back(seconds_since(t0));
    if (status != 0) std::printf("run %d: exit status %d (the suite did not pass)\n", k + 1, status);
    std::printf("run %d: %.2f s\n", k + 1, times.back());
    std::fflush(stdout);
  }
  std::printf("default suite: median %.2f s over %d runs (goal < 3 s)\n", median(times), o.suite_repeats);
}

/// Per-particle h on a graded set: the lattice graded along every axis so that h = --h-over-dx
/// V^(1/d) grows by `spread` from one corner to the other, perturbed by 0.1 of the smallest
/// spacing. Times, side by side: the uniform search at the median radius (what a
/// single h costs on these particles), the variable-radius search in each mode, and cspm's
/// evaluation (long double) uniform and per mode.
template <int Dim>
void variable_h_dim(const BenchArgs& o, double spread) {
  using S = long double;
  const int per_axis = std::max(4, static_cast<int>(std::lround(std::pow(static_cast<double>(o.n), 1.0 / Dim))));
  std::array<int, Dim> counts{};
  counts.fill(per_axis);
  const S ratio = std::pow(S(spread), S(1) / S(per_axis - 1));  // the spacing, and h, grow by `spread` along each axis
  auto particles = graded_lattice<Dim, S>(counts, S(1) / S(per_axis), ratio, Vec<Dim, S>::Zero());
  perturb(particles, S(0.1) / S(per_axis), 1);
  smoothing_from_volumes(particles, S(o.h_over_dx));
  auto& f = particles.set_field("f");
  for (std::size_t j = 0; j < particles.size(); ++j) f[j] = std::sin(S(2) * particles.positions[j][0] + S(0.3));
  const auto kernel = Kernel::from_name(o.kernel);
  std::vector<S> sorted_h = particles.h;
  std::sort(sorted_h.begin(), sorted_h.end());
  const S h_median = sorted_h[sorted_h.size() / 2];
  const auto radii = support_radii(particles, kernel);
  const auto scheme = make_scheme<Dim, S>("cspm");
  std::printf("%dD: %zu particles, h from %.3g to %.3g (x%.1f), median %.3g\n", Dim, particles.size(), static_cast<double>(sorted_h.front()),
              static_cast<double>(sorted_h.back()), static_cast<double>(sorted_h.back() / sorted_h.front()), static_cast<double>(h_median));
  std::printf("  %-22s %10s %12s %14s %12s\n", "search", "nb/part", "search [s]", "ns/pair", "cspm [s]");
  const auto row = [&](const char* what, const NeighborLists& nb, double t_search, double t_eval) {
    const double pairs = static_cast<double>(nb.indices.size());
    std::printf("  %-22s %10.1f %12.4f %14.2f %12.4f\n", what, pairs / static_cast<double>(particles.size()), t_search,
                1e9 * t_search / pairs, t_eval);
  };
  NeighborLists nb;
  const double t_uniform = time_median(o.repeats, [&] { nb = find_neighbors<Dim, S>(particles.positions, S(kernel.support()) * h_median); });
  const double e_uniform = time_median(o.repeats, [&] { (void)evaluate(*scheme, particles, nb, kernel, h_median, EvaluationRequest{}, default_cond_max<S>()); });
  row("uniform (median h)", nb, t_uniform, e_uniform);
  for (const HMode mode : all_h_modes) {
    const double t = time_median(o.repeats, [&] { nb = find_neighbors<Dim, S>(particles.positions, radii, mode); });
    const auto smoothing = Smoothing<S>::variable(mode);
    const double e = time_median(o.repeats, [&] { (void)evaluate(*scheme, particles, nb, kernel, smoothing, EvaluationRequest{}, default_cond_max<S>()); });
    row((std::string("per-particle, ") + to_string(mode)).c_str(), nb, t, e);
  }
}

void section_variable_h(const BenchArgs& o) {
  std::printf("\n== variable-h: per-particle h on graded sets (h = %g V^(1/d)), long double, all threads, medians of %d ==\n",
              o.h_over_dx, o.repeats);
  for (const double spread : {2.0, 4.0}) {
    std::printf("-- h spread x%g from corner to corner --\n", spread);
    variable_h_dim<2>(o, spread);
    variable_h_dim<3>(o, spread);
  }
}

template <typename S>
void file_rates(const ParticleSet<2, S>& particles, const BenchArgs& o, const Kernel& kernel, S h) {
  Evaluation<2, S> ev;
  const Rate r = rate_batch<2, S>("cspm", particles, kernel, h, o.repeats, 1, &ev);
  print_rate(r);
  const double n = static_cast<double>(r.n);
  const char* scalar = std::is_same_v<S, double> ? "double" : "long-double";
  std::printf("result: cspm %s with-search %.6g cached %.6g\n", scalar, n / (r.t_eval + r.t_search), n / r.t_eval);
  if (o.bound) {
    const Packed p = packed_rate<2, S>(particles, kernel, h, o.repeats, r, ev);
    print_packed_header();
    print_packed(r, p);
    std::printf("result: packed %s with-search %.6g cached %.6g agreement %.3g\n", scalar, p.with_search, p.rate,
                p.max_diff / p.scale);
  }
  if constexpr (std::is_same_v<S, double>) {
    if (!o.values.empty()) {
      std::string text = "d_x,d_y,status\n";
      for (std::size_t i = 0; i < ev.targets.size(); ++i)
        text += fmt::format("{:.17g},{:.17g},{}\n", ev.value(i, 1), ev.value(i, 2), to_string(ev.diagnostics[i].status));
      write_file_atomically(o.values, text);
    }
  }
}

int run_particles(const BenchArgs& o) {
  if (o.h.empty()) throw InputError("--particles needs --h");
  const auto h = parse_number<long double>(o.h);
  if (!h || !(*h > 0)) throw InputError("--h: '" + o.h + "' is not a positive number");
  const Kernel kernel = Kernel::from_name(o.kernel);
  // The file is read (and every precision checked) before a line is printed: a bad file or
  // option leaves no half-printed table.
  std::optional<ParticleSet<2, double>> in_double;
  std::optional<ParticleSet<2, long double>> in_long_double;
  const auto precisions = split_commas(o.precision);
  for (const auto& p : precisions) {
    if (p == "double") { if (!in_double) in_double = read_particle_csv<2, double>(o.particles); }
    else if (p == "long-double") { if (!in_long_double) in_long_double = read_particle_csv<2, long double>(o.particles); }
    else throw InputError("--precision: '" + p + "' is not double or long-double");
  }
  std::printf("machine: %u hardware threads, %s; one thread; medians of %d; kernel %s, h = %s\n",
              std::thread::hardware_concurrency(), cpu_model().c_str(), o.repeats, o.kernel.c_str(), o.h.c_str());
  print_rate_header();
  for (const auto& p : precisions) {
    if (p == "double") file_rates<double>(*in_double, o, kernel, static_cast<double>(*h));
    else file_rates<long double>(*in_long_double, o, kernel, *h);
  }
  return exit_code::ok;
}

/// The sections of --sections, in the order they run.
constexpr std::array<std::string_view, 7> section_names{"rates", "threads", "scaling", "arithmetic", "bound", "variable-h", "suite"};

}  // namespace

void register_bench(CLI::App& app, BenchArgs& o) {
  auto* cmd = app.add_subcommand("bench", "Performance figures: rates, threads, scaling, arithmetic bound, packed bound, suite time");
  cmd->footer(
      "Particles: a perturbed lattice (0.1 dx, seed 1) of about --n particles in the unit box, h = --h-over-dx dx.\n"
      "Engines: generic = the library's evaluate() (stencils, scheme objects, any scheme); batch = evaluate_batch()\n"
      "(sph, shepard, cspm; spatially sorted, vectorised in double). Search: find_neighbors (generic) or the\n"
      "BatchGrid build (batch). Figures, not a test: the machine is noisy, compare ratios from one run.\n"
      "docs/performance.md has the figures and the commands that produced them.");
  // The lattice's options: a --particles run times the file's particles only and would ignore them.
  std::vector<CLI::Option*> lattice_only;
  lattice_only.push_back(
      cmd->add_option("--sections", o.sections, "comma-separated: " + fmt::format("{}", fmt::join(section_names, ", ")))->capture_default_str());
  lattice_only.push_back(cmd->add_option("--schemes", o.schemes, "rates: comma-separated scheme names")->capture_default_str());
  lattice_only.push_back(cmd->add_option("--dims", o.dims, "rates: comma-separated dimensions")->capture_default_str());
  cmd->add_option("--precision", o.precision, "comma-separated: double, long-double")->capture_default_str();
  lattice_only.push_back(
      cmd->add_option("--n", o.n, "rates, threads: particles per configuration (rounded to a lattice)")->capture_default_str());
  cmd->add_option("--repeats", o.repeats, "timed repeats (median)")->capture_default_str();
  lattice_only.push_back(
      cmd->add_option("--max-threads", o.max_threads, "threads: the thread count compared with one")->capture_default_str());
  lattice_only.push_back(cmd->add_option("--suite-repeats", o.suite_repeats, "suite: runs of the default suite")->capture_default_str());
  cmd->add_option("--kernel", o.kernel, "kernel")->capture_default_str();
  lattice_only.push_back(cmd->add_option("--h-over-dx", o.h_over_dx, "smoothing length in lattice spacings")->capture_default_str());
  lattice_only.push_back(cmd->add_option("--numbering", o.numbering,
                                         "lattice (x fastest), reversed (the last axis fastest: y in 2D, z in 3D, as "
                                         "numpy's mgrid and bench/pysph_compare.py) or shuffled (renumbered at random, "
                                         "seed 2): what the particles' order costs")
                             ->check(CLI::IsMember({"lattice", "reversed", "shuffled"}))
                             ->capture_default_str());
  auto* particles = cmd->add_option("--particles", o.particles, "time the batch cspm on this 2D particle CSV only (needs --h)");
  for (auto* option : lattice_only) particles->excludes(option);
  // ... and the file's options mean nothing without a file.
  cmd->add_option("--h", o.h, "with --particles: the smoothing length")->needs(particles);
  cmd->add_flag("--bound", o.bound, "with --particles: also the packed (neighbours-only) cspm, as in --sections bound")
      ->needs(particles);
  cmd->add_option("--values", o.values, "with --particles: write the double gradient (d_x,d_y,status) here")->needs(particles);
}

int bench_command(const BenchArgs& o) {
  if (o.repeats < 1) throw InputError("--repeats must be at least 1");
  if (o.n < 8) throw InputError("--n must be at least 8");
  if (!(o.h_over_dx > 0)) throw InputError("--h-over-dx must be positive");
  if (o.max_threads < 1) throw InputError("--max-threads must be at least 1");
  if (!o.particles.empty()) return run_particles(o);
  const auto sections = split_commas(o.sections);
  for (const auto& s : sections)
    if (std::find(section_names.begin(), section_names.end(), s) == section_names.end())
      throw InputError("--sections: '" + s + "' is not one of " + fmt::format("{}", fmt::join(section_names, ", ")));
  const auto want = [&](const char* s) { return std::find(sections.begin(), sections.end(), s) != sections.end(); };
  std::printf("machine: %u hardware threads, %s; kernel %s, h = %g dx; medians of %d repeats\n",
              std::thread::hardware_concurrency(), cpu_model().c_str(), o.kernel.c_str(), o.h_over_dx, o.repeats);
  std::printf("particles: lattices in the unit box perturbed by 0.1 dx, SplitMix64 seed 1%s\n",
              o.numbering == "shuffled"   ? "; numbered at random (shuffle, seed 2)"
              : o.numbering == "reversed" ? "; numbered with the last axis fastest (y in 2D, z in 3D)"
                                          : "; numbered x fastest");
  if (want("rates")) section_rates(o);
  if (want("threads")) section_threads(o);
  if (want("scaling")) section_scaling(o);
  if (want("arithmetic")) section_arithmetic(o);
  if (want("bound")) section_bound(o);
  if (want("variable-h")) section_variable_h(o);
  if (want("suite")) section_suite(o);
  return exit_code::ok;
}

}  // namespace mfv::cli
