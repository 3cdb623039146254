// libFuzzer target: the two neighbour searches against the brute-force twin (every pair tested),
// not a parser. The bytes choose a dimension (1-3), a scalar (double, long double), a radius
// 2^e (e in [-450, 450] in double, [-4000, 4000] in long double: both sides of the long double
// prefilter's bypass), a box of 1 to 1e18 radii (grids of up to ~1e18 cells per axis, dense
// and sparse), an offset of the box from the origin, and up to 48 points: uniform in the box,
// or placed at the radius (a few ulps inside or outside) from an earlier point, along an axis
// or a diagonal. Properties, each an abort when broken:
// - find_neighbors == find_neighbors_brute_force, list by list (same indices, same order);
// - find_neighbors_of(targets) == the full lists at the targets, empty elsewhere;
// - the batch loops' neighbour counts (evaluate_batch "shepard", Diagnostics::n_neighbors:
//   the BatchGrid's rows and x windows, and in long double its double prefilter) == the sizes
//   of the brute-force lists, and its statuses and Shepard values those of the generic
//   evaluate() (values to round-off);
// - the batch's bits do not depend on the numbering: the set numbered backwards gives every
//   particle the same value, condition number and diagnostics, bit for bit, unless two points
//   coincide (the one case the grid orders by index; docs/design.md, "Performance"). Points placed along an
//   axis from an earlier one share its other coordinates: the ties the grid breaks by position.
// A fuzzer of this kind found the grid's binning bug (fixed in fa27b10); this target keeps it in
// the repository (docs/robustness.md, "Fuzzing").
#include "fuzz_common.hpp"
#include "../common/same_bits.hpp"

#include "mfv/kernels/kernel.hpp"
#include "mfv/neighbors/neighbor_lists.hpp"
#include "mfv/particles/particle_set.hpp"
#include "mfv/batch/batch.hpp"
#include "mfv/schemes/scheme.hpp"

#include <cmath>
#include <cstring>
#include <limits>
#include <vector>

namespace {

/// Bytes consumed in order; zeros once they run out.
class Bytes {
 public:
  Bytes(const std::uint8_t* data, std::size_t size) : data_(data), size_(size) {}
  std::uint8_t u8() { return pos_ < size_ ? data_[pos_++] : 0; }
  std::uint16_t u16() { return static_cast<std::uint16_t>(u8() | (u8() << 8)); }
  bool empty() const { return pos_ >= size_; }

 private:
  const std::uint8_t* data_;
  std::size_t size_, pos_ = 0;
};

template <typename S>
void fail(const char* what, std::size_t i, std::size_t got, std::size_t want) {
  std::fprintf(stderr, "fuzz_neighbors: %s (%s): particle %zu: %zu, brute force %zu\n", what,
               sizeof(S) == sizeof(double) ? "double" : "long double", i, got, want);
  std::abort();
}

template <int Dim, typename S>
void run(Bytes& in) {
  constexpr int max_exp = sizeof(S) == sizeof(double) ? 450 : 4000;
  const int e = static_cast<int>(in.u16() % (2 * max_exp + 1)) - max_exp;
  const S radius = std::ldexp(S(1), e);
  const S box = radius * std::pow(S(10), S(in.u8()) * S(18) / S(255));
  const std::uint8_t off = in.u8();
  const S offset = (off & 1 ? -1 : 1) * (off < 128 ? S(0) : box * std::pow(S(10), S((off >> 1) & 63) * S(6) / S(63)));
  const std::size_t n = 1 + in.u8() % 48;
  std::vector<mfv::Vec<Dim, S>> pts;
  pts.reserve(n);
  while (pts.size() < n) {
    const std::uint8_t op = in.u8();
    mfv::Vec<Dim, S> x;
    if (op < 128 || pts.empty()) {
      for (int a = 0; a < Dim; ++a) x[a] = offset + box * S(in.u16()) / S(65535);
    } else {
      // At the radius from an earlier point: along an axis or a diagonal, k ulps off.
      const auto& p = pts[in.u8() % pts.size()];
      const std::uint8_t dir = in.u8();
      const int k = static_cast<int>(in.u8() % 9) - 4;
      S u[Dim], norm = 0;
      for (int a = 0; a < Dim; ++a) {
        u[a] = (dir >> a) & 1 ? S((dir >> (a + 3)) & 1 ? -1 : 1) : S(0);
        norm += u[a] * u[a];
      }
      if (norm == 0) u[0] = norm = 1;
      S dist = radius / std::sqrt(norm);
      for (int s = 0; s < (k < 0 ? -k : k); ++s) dist = std::nextafter(dist, k < 0 ? S(0) : std::numeric_limits<S>::infinity());
      for (int a = 0; a < Dim; ++a) x[a] = p[a] + u[a] * dist;
    }
    bool finite = true;
    for (int a = 0; a < Dim; ++a) finite = finite && std::isfinite(x[a]);
    if (!finite) return;  // outside the scalar's range: nothing to compare
    pts.push_back(x);
  }
  const std::span<const mfv::Vec<Dim, S>> span(pts);
  mfv::NeighborLists fast, brute;
  mfv::fuzz::expect_no_error("find_neighbors", [&] {
    fast = mfv::find_neighbors<Dim, S>(span, radius);
    brute = mfv::find_neighbors_brute_force<Dim, S>(span, radius);
  });
  for (std::size_t i = 0; i < n; ++i) {
    const auto a = fast.of(i), b = brute.of(i);
    if (a.size() != b.size() || !std::equal(a.begin(), a.end(), b.begin())) fail<S>("find_neighbors", i, a.size(), b.size());
  }
  // Every third particle as a target.
  std::vector<mfv::Index> targets;
  for (std::size_t i = in.u8() % 3; i < n; i += 3) targets.push_back(static_cast<mfv::Index>(i));
  mfv::NeighborLists some;
  mfv::fuzz::expect_no_error("find_neighbors_of", [&] { some = mfv::find_neighbors_of<Dim, S>(span, radius, targets); });
  for (std::size_t i = 0, t = 0; i < n; ++i) {
    const bool wanted = t < targets.size() && targets[t] == i;
    const auto a = some.of(i), b = brute.of(i);
    if (wanted ? (a.size() != b.size() || !std::equal(a.begin(), a.end(), b.begin())) : !a.empty())
      fail<S>("find_neighbors_of", i, a.size(), wanted ? b.size() : 0);
    t += wanted ? 1 : 0;
  }
  // The batch loops' own search: cubic spline (support 2 h), so h = radius / 2 exactly.
  mfv::ParticleSet<Dim, S> set;
  for (const auto& x : pts) set.add(x, S(1));
  std::vector<S> field(n);
  for (std::size_t j = 0; j < n; ++j) field[j] = S(1) + S(j % 7) / S(8);
  set.set_field("f") = field;
  const auto kernel = mfv::Kernel::from_name("cubic");
  const S h = radius / 2;
  if (S(kernel.support()) * h != radius) return;  // radius / 2 underflowed
  mfv::fuzz::expect_no_error("evaluate_batch", [&] {
    const mfv::BatchGrid<Dim, S> grid(set, radius);
    const S cond_max = S(1) / std::numeric_limits<S>::epsilon();
    const auto ev = mfv::evaluate_batch<Dim, S>("shepard", grid, field, kernel, h, cond_max, 1);
    const auto generic = mfv::evaluate(*mfv::make_scheme<Dim, S>("shepard"), set, kernel, h, mfv::EvaluationRequest{}, cond_max);
    for (std::size_t i = 0; i < n; ++i) {
      const auto got = static_cast<std::size_t>(ev.diagnostics[i].n_neighbors);
      if (got != brute.of(i).size()) fail<S>("evaluate_batch", i, got, brute.of(i).size());
      // Status and value against the generic engine's (Shepard: a weighted mean of f in [1, 2], two
      // sums of positive terms, so within 8 (n + 1) eps of max |f| = 2). The clang build's batch
      // differed here (libstdc++'s where() under clang with AVX-512; lib/batch/src/simd.hpp, pick()).
      const auto& dg = generic.diagnostics[i];
      if (ev.diagnostics[i].status != dg.status) {
        std::fprintf(stderr, "fuzz_neighbors: evaluate_batch (%s): particle %zu: status %s, generic %s\n",
                     sizeof(S) == sizeof(double) ? "double" : "long double", i, mfv::to_string(ev.diagnostics[i].status),
                     mfv::to_string(dg.status));
        std::abort();
      }
      if (dg.status != mfv::SolveStatus::ok) continue;
      const S tol = S(16) * S(got + 1) * std::numeric_limits<S>::epsilon();
      if (!(std::fabs(ev.value(i, 0) - generic.value(i, 0)) <= tol)) {
        std::fprintf(stderr, "fuzz_neighbors: evaluate_batch (%s): particle %zu: shepard %.20Lg, generic %.20Lg\n",
                     sizeof(S) == sizeof(double) ? "double" : "long double", i, static_cast<long double>(ev.value(i, 0)),
                     static_cast<long double>(generic.value(i, 0)));
        std::abort();
      }
    }
    bool coincident = false;
    for (std::size_t i = 0; i < n && !coincident; ++i)
      for (std::size_t j = 0; j < i && !coincident; ++j) coincident = pts[i] == pts[j];
    if (coincident) return;
    mfv::ParticleSet<Dim, S> backwards;
    std::vector<S> backwards_field(n);
    for (std::size_t k = 0; k < n; ++k) {
      backwards.add(pts[n - 1 - k], S(1));
      backwards_field[k] = field[n - 1 - k];
    }
    const auto rev = mfv::evaluate_batch<Dim, S>("shepard", mfv::BatchGrid<Dim, S>(backwards, radius), backwards_field,
                                                 kernel, h, cond_max, 1);
    for (std::size_t i = 0; i < n; ++i) {
      const auto &d = ev.diagnostics[i], &r = rev.diagnostics[n - 1 - i];
      if (!mfv::test::same_value_bits(ev.value(i, 0), rev.value(n - 1 - i, 0)) ||
          !mfv::test::same_value_bits(d.cond, r.cond) || d.status != r.status ||
          d.n_neighbors != r.n_neighbors || d.n_same_side != r.n_same_side) {
        std::fprintf(stderr, "fuzz_neighbors: evaluate_batch (%s): particle %zu: %.20Lg numbered backwards %.20Lg\n",
                     sizeof(S) == sizeof(double) ? "double" : "long double", i, static_cast<long double>(ev.value(i, 0)),
                     static_cast<long double>(rev.value(n - 1 - i, 0)));
        std::abort();
      }
    }
  });
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  Bytes in(data, size);
  const std::uint8_t head = in.u8();
  const int dim = 1 + head % 3;
  const bool wide = (head / 3) % 2 == 1;
  if (wide) {
    if (dim == 1) run<1, long double>(in);
    else if (dim == 2) run<2, long double>(in);
    else run<3, long double>(in);
  } else {
    if (dim == 1) run<1, double>(in);
    else if (dim == 2) run<2, double>(in);
    else run<3, double>(in);
  }
  return 0;
}
