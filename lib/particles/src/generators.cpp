#include "mfv/particles/generators.hpp"

#include "mfv/core/error.hpp"
#include "mfv/core/format.hpp"

#include <cmath>
#include <limits>
#include <numeric>
#include <utility>
#include <vector>

namespace mfv {

std::uint64_t SplitMix64::next() {
  std::uint64_t z = (state_ += 0x9E3779B97F4A7C15ull);
  z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
  z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
  return z ^ (z >> 31);
}

template <typename Scalar>
Scalar SplitMix64::uniform() {
  constexpr int bits = std::numeric_limits<Scalar>::digits < 64 ? std::numeric_limits<Scalar>::digits : 64;
  const std::uint64_t r = next() >> (64 - bits);
  return std::ldexp(static_cast<Scalar>(r), -bits);
}

namespace {

/// The loop bounds of a part: all of every axis but part.axis.
template <int Dim>
void part_bounds(const std::array<int, Dim>& counts, const LatticePart* part, int (&first)[3], int (&end)[3]) {
  for (int a = 0; a < 3; ++a) first[a] = 0, end[a] = a < Dim ? counts[static_cast<std::size_t>(a)] : 1;
  if (!part) return;
  if (part->axis < 0 || part->axis >= Dim || part->first < 0 || part->end <= part->first || part->end > end[part->axis])
    throw InputError("lattice part: planes " + std::to_string(part->first) + ".." + std::to_string(part->end) + " along axis " +
                     std::to_string(part->axis) + " are not a part of the lattice");
  first[part->axis] = part->first;
  end[part->axis] = part->end;
}

template <int Dim>
void check_counts(const std::array<int, Dim>& counts, const LatticePart* part) {
  long total = 1;
  for (int a = 0; a < Dim; ++a) {
    const int c = counts[static_cast<std::size_t>(a)];
    if (c <= 0) throw InputError("lattice: particle counts must be positive, got " + std::to_string(c));
    total *= part && part->axis == a ? part->end - part->first : c;
    if (total > 100'000'000) throw InputError("lattice: more than 1e8 particles requested");
  }
}

/// The lattice, or its part: positions origin + (i, j, k) dx.
template <int Dim, typename Scalar>
ParticleSet<Dim, Scalar> uniform_lattice(const std::array<int, Dim>& counts, Scalar dx, const Vec<Dim, Scalar>& origin,
                                         const LatticePart* part) {
  if (!(dx > Scalar(0)) || !std::isfinite(dx))
    throw InputError("lattice: spacing must be positive and finite, got " + format_roundtrip(dx));
  check_counts<Dim>(counts, part);
  int first[3], end[3], idx[3], n[3] = {1, 1, 1};
  part_bounds<Dim>(counts, part, first, end);
  for (int a = 0; a < Dim; ++a) n[a] = counts[static_cast<std::size_t>(a)];
  ParticleSet<Dim, Scalar> set;
  set.positions.reserve(static_cast<std::size_t>(end[0] - first[0]) * static_cast<std::size_t>(end[1] - first[1]) *
                        static_cast<std::size_t>(end[2] - first[2]));
  const Scalar volume = std::pow(dx, Dim);
  for (idx[2] = first[2]; idx[2] < end[2]; ++idx[2])
    for (idx[1] = first[1]; idx[1] < end[1]; ++idx[1])
      for (idx[0] = first[0]; idx[0] < end[0]; ++idx[0]) {
        Vec<Dim, Scalar> x;
        for (int a = 0; a < Dim; ++a) x[a] = origin[a] + static_cast<Scalar>(idx[a]) * dx;
        set.add(x, volume, 0);
        if (part && part->global)
          part->global->push_back(static_cast<std::size_t>(idx[0]) +
                                  static_cast<std::size_t>(n[0]) * (static_cast<std::size_t>(idx[1]) + static_cast<std::size_t>(n[1]) * static_cast<std::size_t>(idx[2])));
      }
  std::string shape;
  for (int a = 0; a < Dim; ++a) shape += (a ? "x" : "") + std::to_string(counts[static_cast<std::size_t>(a)]);
  set.provenance.push_back("generator: lattice " + shape + ", dx = " + format_roundtrip(dx));
  if (part)
    set.provenance.back() += ", planes " + std::to_string(part->first) + ".." + std::to_string(part->end - 1) + " along " + "xyz"[part->axis];
  return set;
}

/// The graded lattice, or its part (ratio 1: uniform_lattice).
template <int Dim, typename Scalar>
ParticleSet<Dim, Scalar> graded(const std::array<int, Dim>& counts, Scalar dx, Scalar ratio, const Vec<Dim, Scalar>& origin,
                                const LatticePart* part) {
  if (!(ratio >= Scalar(1)) || !std::isfinite(ratio)) throw InputError("graded lattice: the ratio must be at least 1");
  auto set = uniform_lattice<Dim, Scalar>(counts, dx, origin, part);
  if (ratio == Scalar(1)) return set;
  std::array<LatticeAxis<Scalar>, Dim> axis;
  for (int a = 0; a < Dim; ++a) axis[static_cast<std::size_t>(a)] = lattice_axis<Scalar>(counts[static_cast<std::size_t>(a)], dx, ratio, origin[a]);
  std::size_t j = 0;
  int first[3], end[3], idx[3];
  part_bounds<Dim>(counts, part, first, end);
  for (idx[2] = first[2]; idx[2] < end[2]; ++idx[2])
    for (idx[1] = first[1]; idx[1] < end[1]; ++idx[1])
      for (idx[0] = first[0]; idx[0] < end[0]; ++idx[0], ++j) {
        Scalar v = 1;
        for (int a = 0; a < Dim; ++a) {
          set.positions[j][a] = axis[static_cast<std::size_t>(a)].coordinate[static_cast<std::size_t>(idx[a])];
          v *= axis[static_cast<std::size_t>(a)].width[static_cast<std::size_t>(idx[a])];
        }
        set.volumes[j] = v;
      }
  set.provenance.back() += ", graded by the ratio " + format_roundtrip(ratio);
  return set;
}

}  // namespace

template <typename Scalar>
LatticeAxis<Scalar> lattice_axis(int n, Scalar dx, Scalar ratio, Scalar origin) {
  if (!(ratio >= Scalar(1)) || !std::isfinite(ratio)) throw InputError("graded lattice: the ratio must be at least 1");
  LatticeAxis<Scalar> axis;
  axis.coordinate.resize(static_cast<std::size_t>(n));
  axis.width.resize(static_cast<std::size_t>(n));
  Scalar x = origin, step = dx;
  for (int k = 0; k < n; ++k) {
    axis.coordinate[static_cast<std::size_t>(k)] = ratio == Scalar(1) ? origin + static_cast<Scalar>(k) * dx : x;
    axis.width[static_cast<std::size_t>(k)] = step;
    if (k + 1 < n) {
      x += step;
      step *= ratio;
    }
  }
  if (n > 1) axis.width[static_cast<std::size_t>(n - 1)] = axis.width[static_cast<std::size_t>(n - 2)];
  return axis;
}

template <int Dim, typename Scalar>
ParticleSet<Dim, Scalar> lattice(const std::array<int, Dim>& counts, Scalar dx, const Vec<Dim, Scalar>& origin) {
  return uniform_lattice<Dim, Scalar>(counts, dx, origin, nullptr);
}

template <int Dim, typename Scalar>
ParticleSet<Dim, Scalar> graded_lattice(const std::array<int, Dim>& counts, Scalar dx, Scalar ratio, const Vec<Dim, Scalar>& origin) {
  return graded<Dim, Scalar>(counts, dx, ratio, origin, nullptr);
}

template <int Dim, typename Scalar>
ParticleSet<Dim, Scalar> lattice_part(const std::array<int, Dim>& counts, Scalar dx, Scalar ratio, const Vec<Dim, Scalar>& origin,
                                      const LatticePart& part) {
  if (part.global) part.global->clear();
  return graded<Dim, Scalar>(counts, dx, ratio, origin, &part);
}

template <int Dim, typename Scalar>
ParticleSet<Dim, Scalar> stepped_lattice(const std::array<int, Dim>& counts, Scalar dx, int step, const Vec<Dim, Scalar>& origin) {
  if (step < 2) throw InputError("stepped lattice: the step must be an integer of at least 2");
  if (counts[0] % (2 * step) != 0)
    throw InputError("stepped lattice: the count along x (" + std::to_string(counts[0]) + ") must be a multiple of 2 step (" +
                     std::to_string(2 * step) + ")");
  for (int a = 1; a < Dim; ++a)
    if (counts[static_cast<std::size_t>(a)] % step != 0)
      throw InputError("stepped lattice: the count along axis " + std::to_string(a) + " (" + std::to_string(counts[static_cast<std::size_t>(a)]) +
                       ") must be a multiple of the step (" + std::to_string(step) + ")");
  std::array<int, Dim> fine = counts, coarse{};
  fine[0] = counts[0] / 2;
  coarse[0] = counts[0] / 2 / step;
  for (int a = 1; a < Dim; ++a) coarse[static_cast<std::size_t>(a)] = counts[static_cast<std::size_t>(a)] / step;
  auto set = lattice<Dim, Scalar>(fine, dx, origin);
  const Scalar wide = Scalar(step) * dx;
  Vec<Dim, Scalar> start = origin;
  start[0] += Scalar(fine[0] - 1) * dx + (dx + wide) / 2;
  for (int a = 1; a < Dim; ++a) start[a] += (wide - dx) / 2;
  const auto upper = lattice<Dim, Scalar>(coarse, wide, start);
  for (std::size_t j = 0; j < upper.size(); ++j) set.add(upper.positions[j], upper.volumes[j], 0);
  set.provenance.back() += ", the upper half along x at " + std::to_string(step) + " dx (stepped lattice)";
  return set;
}

template <int Dim, typename Scalar>
void add_box_walls(ParticleSet<Dim, Scalar>& set, const std::array<int, Dim>& counts, Scalar dx, const Vec<Dim, Scalar>& origin,
                   int layers, const std::array<bool, 3>& walled) {
  if (layers < 1 || layers > 3) throw InputError("wall layers: expected 1, 2 or 3, got " + std::to_string(layers));
  bool any = false;
  for (int a = 0; a < Dim; ++a) any = any || walled[static_cast<std::size_t>(a)];
  if (!any) throw InputError("wall layers: no axis to put walls on (every axis is periodic)");
  if (set.wall.empty()) set.wall.assign(set.size(), 0);
  int lo[3] = {0, 0, 0}, hi[3] = {1, 1, 1}, idx[3];
  for (int a = 0; a < Dim; ++a) {
    const auto u = static_cast<std::size_t>(a);
    lo[a] = walled[u] ? -layers : 0;
    hi[a] = counts[u] + (walled[u] ? layers : 0);
  }
  const Scalar volume = std::pow(dx, Dim);
  for (idx[2] = lo[2]; idx[2] < hi[2]; ++idx[2])
    for (idx[1] = lo[1]; idx[1] < hi[1]; ++idx[1])
      for (idx[0] = lo[0]; idx[0] < hi[0]; ++idx[0]) {
        bool inside = true;
        for (int a = 0; a < Dim; ++a) inside = inside && idx[a] >= 0 && idx[a] < counts[static_cast<std::size_t>(a)];
        if (inside) continue;
        Vec<Dim, Scalar> x;
        for (int a = 0; a < Dim; ++a) x[a] = origin[a] + static_cast<Scalar>(idx[a]) * dx;
        set.add(x, volume, 0);
        set.wall.back() = 1;
      }
  set.provenance.push_back(std::to_string(layers) + " layer(s) of wall particles beyond the box");
}

template <int Dim, typename Scalar>
ParticleSet<Dim, Scalar> ball_with_walls(Scalar radius, Scalar dx, int layers, const Vec<Dim, Scalar>& centre) {
  if (!(radius > Scalar(0)) || !std::isfinite(radius)) throw InputError("ball: the radius must be positive and finite");
  if (!(dx > Scalar(0)) || !(dx < radius)) throw InputError("ball: the spacing must be positive and below the radius");
  if (layers < 0 || layers > 3) throw InputError("wall layers: expected 0 to 3, got " + std::to_string(layers));
  const Scalar outer = radius + Scalar(layers) * dx;
  const long n = static_cast<long>(std::ceil(outer / dx));
  if (std::pow(2.0 * static_cast<double>(n) + 1, Dim) > 1e8) throw InputError("ball: more than 1e8 lattice points");
  ParticleSet<Dim, Scalar> set;
  const Scalar volume = std::pow(dx, Dim);
  long lo[3] = {0, 0, 0}, hi[3] = {0, 0, 0}, idx[3];
  for (int a = 0; a < Dim; ++a) lo[a] = -n, hi[a] = n;
  for (idx[2] = lo[2]; idx[2] <= hi[2]; ++idx[2])
    for (idx[1] = lo[1]; idx[1] <= hi[1]; ++idx[1])
      for (idx[0] = lo[0]; idx[0] <= hi[0]; ++idx[0]) {
        Vec<Dim, Scalar> r;
        for (int a = 0; a < Dim; ++a) r[a] = static_cast<Scalar>(idx[a]) * dx;
        const Scalar d = r.norm();
        if (!(d < outer)) continue;
        set.add(centre + r, volume, 0);
        if (layers > 0) {
          set.wall.resize(set.size(), 0);
          set.wall.back() = d < radius ? 0 : 1;
        }
      }
  set.provenance.push_back("generator: " + std::string(Dim == 2 ? "disk" : Dim == 3 ? "ball" : "segment") + " of radius " +
                           format_roundtrip(radius) + " on a lattice, dx = " + format_roundtrip(dx) + ", " + std::to_string(layers) +
                           " layer(s) of wall particles");
  return set;
}

template <int Dim, typename Scalar>
void perturb(ParticleSet<Dim, Scalar>& particles, Scalar amplitude, std::uint64_t seed) {
  if (!(amplitude >= Scalar(0)) || !std::isfinite(amplitude))
    throw InputError("perturb: amplitude must be non-negative and finite");
  SplitMix64 rng(seed);
  for (std::size_t j = 0; j < particles.size(); ++j) {
    if (particles.is_wall(j)) continue;  // walls stay on their lattice
    auto& x = particles.positions[j];
    for (int a = 0; a < Dim; ++a) x[a] += amplitude * (Scalar(2) * rng.uniform<Scalar>() - Scalar(1));
  }
  particles.provenance.push_back("perturbed: uniform in [-a, a] per coordinate, a = " +
                                 format_roundtrip(amplitude) + ", SplitMix64 seed = " +
                                 std::to_string(seed));
}

template <int Dim, typename Scalar>
void perturb_part(ParticleSet<Dim, Scalar>& particles, Scalar amplitude, std::uint64_t seed, std::span<const std::size_t> global) {
  if (!(amplitude >= Scalar(0)) || !std::isfinite(amplitude))
    throw InputError("perturb: amplitude must be non-negative and finite");
  if (global.size() != particles.size()) throw InputError("perturb: a global index per particle is needed");
  for (std::size_t j = 0; j < particles.size(); ++j) {
    if (particles.is_wall(j)) throw InputError("perturb: a part of a set with wall particles");
    SplitMix64 rng(seed);
    rng.discard(static_cast<std::uint64_t>(Dim) * global[j]);
    auto& x = particles.positions[j];
    for (int a = 0; a < Dim; ++a) x[a] += amplitude * (Scalar(2) * rng.uniform<Scalar>() - Scalar(1));
  }
  particles.provenance.push_back("perturbed: uniform in [-a, a] per coordinate, a = " + format_roundtrip(amplitude) +
                                 ", SplitMix64 seed = " + std::to_string(seed) + " (a part)");
}

template <int Dim, typename Scalar>
void renumber(ParticleSet<Dim, Scalar>& particles, std::span<const std::size_t> perm, const std::string& why) {
  const std::size_t n = particles.size();
  if (perm.size() != n)
    throw InputError("renumber: the permutation has " + std::to_string(perm.size()) + " entries for " +
                     std::to_string(n) + " particles");
  std::vector<char> seen(n, 0);
  for (std::size_t k = 0; k < n; ++k) {
    if (perm[k] >= n || seen[perm[k]])
      throw InputError("renumber: entry " + std::to_string(k) + " (" + std::to_string(perm[k]) +
                       ") makes it no permutation of 0.." + std::to_string(n - 1));
    seen[perm[k]] = 1;
  }
  const auto permute = [&](auto& column) {
    auto old = column;
    for (std::size_t k = 0; k < n; ++k) column[k] = old[perm[k]];
  };
  permute(particles.positions);
  permute(particles.volumes);
  permute(particles.sides);
  if (!particles.h.empty()) permute(particles.h);
  if (!particles.wall.empty()) permute(particles.wall);
  for (auto& column : particles.fields) permute(column);
  particles.provenance.push_back(why);
}

template <int Dim, typename Scalar>
std::vector<std::size_t> shuffle(ParticleSet<Dim, Scalar>& particles, std::uint64_t seed) {
  const std::size_t n = particles.size();
  std::vector<std::size_t> perm(n);
  std::iota(perm.begin(), perm.end(), std::size_t{0});
  SplitMix64 rng(seed);
  for (std::size_t k = n; k-- > 1;) std::swap(perm[k], perm[static_cast<std::size_t>(rng.next() % (k + 1))]);
  renumber(particles, std::span<const std::size_t>(perm),
           "shuffled: renumbered by a Fisher-Yates permutation, SplitMix64 seed = " + std::to_string(seed));
  return perm;
}

namespace seed {

namespace {
template <typename Scalar>
ParticleSet<1, Scalar> row(int first, int last, Scalar interface_x) {
  ParticleSet<1, Scalar> set;
  for (int p = first; p <= last; ++p) {
    Vec<1, Scalar> x;
    x[0] = Scalar(p);
    set.add(x, Scalar(1), Scalar(p) > interface_x ? 1 : 0);
  }
  return set;
}

template <typename Scalar>
void check_range(const char* what, Scalar v, Scalar lo, bool lo_closed, Scalar hi, bool hi_closed) {
  const bool ok = (lo_closed ? v >= lo : v > lo) && (hi_closed ? v <= hi : v < hi);
  if (!ok || !std::isfinite(v))
    throw InputError(std::string(what) + " = " + format_roundtrip(v) + " is outside the paper's range " +
                     (lo_closed ? "[" : "(") + format_roundtrip(lo) + ", " + format_roundtrip(hi) +
                     (hi_closed ? "]" : ")"));
}
}  // namespace

template <typename Scalar>
ParticleSet<1, Scalar> fig2(Scalar m, Scalar n) {
  check_range("fig2: m (move of particle 11)", m, Scalar(-0.5), true, Scalar(0.5), false);
  check_range("fig2: n (move of particle 12)", n, Scalar(-0.5), true, Scalar(1), false);
  auto set = row<Scalar>(1, 20, Scalar(10.5));
  set.positions[10][0] += m;
  set.positions[11][0] += n;
  set.provenance.push_back("generator: Yan & Xu 2015 Fig. 2, x = 1..20, interface x = 10.5, m = " +
                           format_roundtrip(m) + ", n = " + format_roundtrip(n));
  return set;
}

template <typename Scalar>
ParticleSet<1, Scalar> fig4() {
  auto set = row<Scalar>(1, 20, Scalar(10));
  set.provenance.push_back("generator: Yan & Xu 2015 Fig. 4, x = 1..20, side 1 for x > 10");
  return set;
}

template <typename Scalar>
ParticleSet<1, Scalar> fig5() {
  auto set = row<Scalar>(7, 14, Scalar(100));
  set.provenance.push_back("generator: Yan & Xu 2015 Fig. 5, x = 7..14, no interface");
  return set;
}

template <typename Scalar>
ParticleSet<1, Scalar> fig6(Scalar m, Scalar n) {
  check_range("fig6: m (move of particle 8)", m, Scalar(-0.5), false, Scalar(0.5), false);
  check_range("fig6: n (move of particle 10)", n, Scalar(0), false, Scalar(0.5), false);
  auto set = row<Scalar>(1, 20, Scalar(10));
  set.positions[7][0] += m;
  set.positions[9][0] += n;
  set.provenance.push_back(
      "generator: Yan & Xu 2015 Fig. 6 (particles 8 and 10 move; sides of Fig. 4), m = " +
      format_roundtrip(m) + ", n = " + format_roundtrip(n));
  return set;
}

template <typename Scalar>
ParticleSet<2, Scalar> fig8() {
  std::vector<Scalar> xs{Scalar(0)};
  Scalar x = 0;
  for (int k = 0;; ++k) {
    x += (k % 2 == 0) ? Scalar(0.25) : Scalar(0.5);
    if (x > Scalar(5)) break;
    xs.push_back(x);
  }
  std::vector<Scalar> all;
  for (auto it = xs.rbegin(); it != xs.rend(); ++it)
    if (*it > Scalar(0)) all.push_back(-*it);
  all.insert(all.end(), xs.begin(), xs.end());
  ParticleSet<2, Scalar> set;
  const Scalar volume = Scalar(0.375) * Scalar(0.25);
  for (int iy = 0; iy <= 40; ++iy) {
    const Scalar y = Scalar(-5) + Scalar(0.25) * Scalar(iy);
    for (const Scalar xv : all) set.add(Vec<2, Scalar>(xv, y), volume, xv >= Scalar(0) ? 1 : 0);
  }
  set.provenance.push_back(
      "generator: Yan & Xu 2015 Fig. 8, y spacing 0.25 in [-5, 5], x spacings 0.25, 0.5, ... "
      "outwards from 0 up to |x| <= 5, V = 0.375 * 0.25, side 1 for x >= 0");
  return set;
}

template ParticleSet<1, double> fig2<double>(double, double);
template ParticleSet<1, long double> fig2<long double>(long double, long double);
template ParticleSet<1, double> fig4<double>();
template ParticleSet<1, long double> fig4<long double>();
template ParticleSet<1, double> fig5<double>();
template ParticleSet<1, long double> fig5<long double>();
template ParticleSet<1, double> fig6<double>(double, double);
template ParticleSet<1, long double> fig6<long double>(long double, long double);
template ParticleSet<2, double> fig8<double>();
template ParticleSet<2, long double> fig8<long double>();

}  // namespace seed

template double SplitMix64::uniform<double>();
template long double SplitMix64::uniform<long double>();
template ParticleSet<1, double> lattice<1, double>(const std::array<int, 1>&, double, const Vec<1, double>&);
template ParticleSet<2, double> lattice<2, double>(const std::array<int, 2>&, double, const Vec<2, double>&);
template ParticleSet<3, double> lattice<3, double>(const std::array<int, 3>&, double, const Vec<3, double>&);
template ParticleSet<1, long double> lattice<1, long double>(const std::array<int, 1>&, long double, const Vec<1, long double>&);
template ParticleSet<2, long double> lattice<2, long double>(const std::array<int, 2>&, long double, const Vec<2, long double>&);
template ParticleSet<3, long double> lattice<3, long double>(const std::array<int, 3>&, long double, const Vec<3, long double>&);
template ParticleSet<1, double> graded_lattice<1, double>(const std::array<int, 1>&, double, double, const Vec<1, double>&);
template ParticleSet<2, double> graded_lattice<2, double>(const std::array<int, 2>&, double, double, const Vec<2, double>&);
template ParticleSet<3, double> graded_lattice<3, double>(const std::array<int, 3>&, double, double, const Vec<3, double>&);
template ParticleSet<1, long double> graded_lattice<1, long double>(const std::array<int, 1>&, long double, long double, const Vec<1, long double>&);
template ParticleSet<2, long double> graded_lattice<2, long double>(const std::array<int, 2>&, long double, long double, const Vec<2, long double>&);
template ParticleSet<3, long double> graded_lattice<3, long double>(const std::array<int, 3>&, long double, long double, const Vec<3, long double>&);
template <int Dim, typename Scalar>
void smoothing_from_volumes(ParticleSet<Dim, Scalar>& particles, Scalar eta) {
  if (!(eta > Scalar(0)) || !std::isfinite(eta)) throw InputError("smoothing_from_volumes: eta must be positive and finite");
  particles.h.resize(particles.size());
  for (std::size_t j = 0; j < particles.size(); ++j)
    particles.h[j] = eta * (Dim == 1 ? particles.volumes[j] : std::pow(particles.volumes[j], Scalar(1) / Scalar(Dim)));
  particles.provenance.push_back("h = " + format_roundtrip(eta) + " V^(1/" + std::to_string(Dim) + ") per particle");
}

template void smoothing_from_volumes<1, double>(ParticleSet<1, double>&, double);
template void smoothing_from_volumes<2, double>(ParticleSet<2, double>&, double);
template void smoothing_from_volumes<3, double>(ParticleSet<3, double>&, double);
template void smoothing_from_volumes<1, long double>(ParticleSet<1, long double>&, long double);
template void smoothing_from_volumes<2, long double>(ParticleSet<2, long double>&, long double);
template void smoothing_from_volumes<3, long double>(ParticleSet<3, long double>&, long double);
template ParticleSet<1, double> stepped_lattice<1, double>(const std::array<int, 1>&, double, int, const Vec<1, double>&);
template ParticleSet<2, double> stepped_lattice<2, double>(const std::array<int, 2>&, double, int, const Vec<2, double>&);
template ParticleSet<3, double> stepped_lattice<3, double>(const std::array<int, 3>&, double, int, const Vec<3, double>&);
template ParticleSet<1, long double> stepped_lattice<1, long double>(const std::array<int, 1>&, long double, int, const Vec<1, long double>&);
template ParticleSet<2, long double> stepped_lattice<2, long double>(const std::array<int, 2>&, long double, int, const Vec<2, long double>&);
template ParticleSet<3, long double> stepped_lattice<3, long double>(const std::array<int, 3>&, long double, int, const Vec<3, long double>&);
#define MFV_WALLS(D, S)                                                                                              \
  template void add_box_walls<D, S>(ParticleSet<D, S>&, const std::array<int, D>&, S, const Vec<D, S>&, int,           \
                                    const std::array<bool, 3>&);                                                    \
  template ParticleSet<D, S> ball_with_walls<D, S>(S, S, int, const Vec<D, S>&);
MFV_WALLS(1, double)
MFV_WALLS(2, double)
MFV_WALLS(3, double)
MFV_WALLS(1, long double)
MFV_WALLS(2, long double)
MFV_WALLS(3, long double)
#undef MFV_WALLS
template LatticeAxis<double> lattice_axis<double>(int, double, double, double);
template LatticeAxis<long double> lattice_axis<long double>(int, long double, long double, long double);
#define MFV_PART(D, S)                                                                                                   \
  template ParticleSet<D, S> lattice_part<D, S>(const std::array<int, D>&, S, S, const Vec<D, S>&, const LatticePart&); \
  template void perturb_part<D, S>(ParticleSet<D, S>&, S, std::uint64_t, std::span<const std::size_t>);
MFV_PART(1, double)
MFV_PART(2, double)
MFV_PART(3, double)
MFV_PART(1, long double)
MFV_PART(2, long double)
MFV_PART(3, long double)
#undef MFV_PART
template void perturb<1, double>(ParticleSet<1, double>&, double, std::uint64_t);
template void perturb<2, double>(ParticleSet<2, double>&, double, std::uint64_t);
template void perturb<3, double>(ParticleSet<3, double>&, double, std::uint64_t);
template void perturb<1, long double>(ParticleSet<1, long double>&, long double, std::uint64_t);
template void perturb<2, long double>(ParticleSet<2, long double>&, long double, std::uint64_t);
template void perturb<3, long double>(ParticleSet<3, long double>&, long double, std::uint64_t);
template void renumber<1, double>(ParticleSet<1, double>&, std::span<const std::size_t>, const std::string&);
template void renumber<1, long double>(ParticleSet<1, long double>&, std::span<const std::size_t>, const std::string&);
template void renumber<2, double>(ParticleSet<2, double>&, std::span<const std::size_t>, const std::string&);
template void renumber<2, long double>(ParticleSet<2, long double>&, std::span<const std::size_t>, const std::string&);
template void renumber<3, double>(ParticleSet<3, double>&, std::span<const std::size_t>, const std::string&);
template void renumber<3, long double>(ParticleSet<3, long double>&, std::span<const std::size_t>, const std::string&);
template std::vector<std::size_t> shuffle<1, double>(ParticleSet<1, double>&, std::uint64_t);
template std::vector<std::size_t> shuffle<2, double>(ParticleSet<2, double>&, std::uint64_t);
template std::vector<std::size_t> shuffle<3, double>(ParticleSet<3, double>&, std::uint64_t);
template std::vector<std::size_t> shuffle<1, long double>(ParticleSet<1, long double>&, std::uint64_t);
template std::vector<std::size_t> shuffle<2, long double>(ParticleSet<2, long double>&, std::uint64_t);
template std::vector<std::size_t> shuffle<3, long double>(ParticleSet<3, long double>&, std::uint64_t);

}  // namespace mfv
