#include "mfv/particles/periodic.hpp"

#include "mfv/core/error.hpp"
#include "mfv/core/format.hpp"

#include <algorithm>
#include <cmath>

namespace mfv {

namespace {

int axis_of(const std::string& name) { return name == "x" ? 0 : name == "y" ? 1 : name == "z" ? 2 : -1; }

}  // namespace

std::array<bool, 3> periodic_axes(const std::vector<std::string>& names, int dim, const std::string& what) {
  std::array<bool, 3> axes{false, false, false};
  for (const auto& name : names) {
    const int a = axis_of(name);
    if (a < 0 || a >= dim) throw InputError("'" + name + "' is not an axis of the " + std::to_string(dim) + "D " + what);
    if (axes[static_cast<std::size_t>(a)]) throw InputError("axis " + name + " given twice");
    axes[static_cast<std::size_t>(a)] = true;
  }
  return axes;
}

template <int Dim>
PeriodicBox<Dim> parse_periodic(const std::string& text, const std::string& option) {
  PeriodicBox<Dim> box;
  const auto bad = [&](const std::string& what) {
    throw InputError((option.empty() ? std::string() : "option " + option + ": ") + what +
                     " (expected AXIS=LO:HI per periodic axis, e.g. x=0:1,y=0:2)");
  };
  if (text.empty()) bad("empty");
  std::size_t start = 0;
  while (start <= text.size()) {
    const std::size_t end = std::min(text.find(',', start), text.size());
    const std::string item = text.substr(start, end - start);
    const auto eq = item.find('='), colon = item.find(':');
    if (eq != 1 || colon == std::string::npos || colon < eq) bad("'" + item + "' is not AXIS=LO:HI");
    std::array<bool, 3> one{false, false, false};
    try {
      one = periodic_axes({item.substr(0, 1)}, Dim, "particles");
    } catch (const InputError& e) {
      bad(e.what());
    }
    const auto axis = static_cast<int>(std::find(one.begin(), one.end(), true) - one.begin());
    if (box.periodic[static_cast<std::size_t>(axis)]) bad("axis " + item.substr(0, 1) + " given twice");
    const auto lo = parse_number<long double>(item.substr(eq + 1, colon - eq - 1));
    const auto hi = parse_number<long double>(item.substr(colon + 1));
    if (!lo || !hi) bad("'" + item + "': the bounds must be finite numbers");
    if (!(*hi > *lo)) bad("'" + item + "': the upper bound must exceed the lower");
    box.periodic[static_cast<std::size_t>(axis)] = true;
    box.lo[static_cast<std::size_t>(axis)] = *lo;
    box.hi[static_cast<std::size_t>(axis)] = *hi;
    start = end + 1;
  }
  return box;
}

template <int Dim, typename Scalar>
ParticleSet<Dim, Scalar> with_periodic_images(const ParticleSet<Dim, Scalar>& particles, const PeriodicBox<Dim>& box, Scalar radius,
                                              const std::string& source, std::vector<Index>* origin) {
  static constexpr const char* axes = "xyz";
  std::array<Scalar, Dim> lo{}, hi{}, length{};
  for (int a = 0; a < Dim; ++a) {
    const auto u = static_cast<std::size_t>(a);
    if (!box.periodic[u]) continue;
    lo[u] = static_cast<Scalar>(box.lo[u]);
    hi[u] = static_cast<Scalar>(box.hi[u]);
    length[u] = hi[u] - lo[u];
    if (!(radius < length[u]))
      throw InputError("periodic box: the support radius " + format_roundtrip(radius) + " is not below the box length " +
                       format_roundtrip(length[u]) + " along " + axes[a] +
                       " (one layer of images would miss neighbours); enlarge the box or reduce h");
  }
  const std::size_t n = particles.size();
  for (std::size_t j = 0; j < n; ++j)
    for (int a = 0; a < Dim; ++a) {
      const auto u = static_cast<std::size_t>(a);
      const Scalar x = particles.positions[j][a];
      if (box.periodic[u] && !(x >= lo[u] && x < hi[u]))
        throw InputError(source + ": particle " + std::to_string(j) + " lies outside the periodic box: " + axes[a] + " = " +
                         format_roundtrip(x) + " is not in [" + format_roundtrip(lo[u]) + ", " + format_roundtrip(hi[u]) + ")");
    }
  ParticleSet<Dim, Scalar> out = particles;
  if (origin) {
    origin->resize(n);
    for (std::size_t j = 0; j < n; ++j) (*origin)[j] = static_cast<Index>(j);
  }
  // Every shift s in {-1, 0, 1} per periodic axis (0 elsewhere) but the zero one, in a fixed order.
  std::vector<std::array<int, Dim>> shifts{{}};
  for (int a = 0; a < Dim; ++a) {
    if (!box.periodic[static_cast<std::size_t>(a)]) continue;
    std::vector<std::array<int, Dim>> next;
    for (const auto& s : shifts)
      for (const int d : {-1, 0, 1}) {
        auto t = s;
        t[static_cast<std::size_t>(a)] = d;
        next.push_back(t);
      }
    shifts = std::move(next);
  }
  for (const auto& s : shifts) {
    bool zero = true;
    for (const int d : s) zero = zero && d == 0;
    if (zero) continue;
    for (std::size_t j = 0; j < n; ++j) {
      Vec<Dim, Scalar> x = particles.positions[j];
      bool near = true;
      for (int a = 0; a < Dim && near; ++a) {
        const auto u = static_cast<std::size_t>(a);
        if (s[u] == 0) continue;
        x[a] += static_cast<Scalar>(s[u]) * length[u];
        near = x[a] >= lo[u] - radius && x[a] < hi[u] + radius;
      }
      if (!near) continue;
      out.positions.push_back(x);
      out.volumes.push_back(particles.volumes[j]);
      out.sides.push_back(particles.sides[j]);
      if (!particles.h.empty()) out.h.push_back(particles.h[j]);
      if (!particles.wall.empty()) out.wall.push_back(particles.wall[j]);
      if (origin) origin->push_back(static_cast<Index>(j));
      for (std::size_t c = 0; c < out.fields.size(); ++c) out.fields[c].push_back(particles.fields[c][j]);
    }
  }
  return out;
}

template <int Dim, typename Scalar>
void wrap_into_box(ParticleSet<Dim, Scalar>& particles, const PeriodicBox<Dim>& box) {
  for (auto& x : particles.positions)
    for (int a = 0; a < Dim; ++a) {
      const auto u = static_cast<std::size_t>(a);
      if (!box.periodic[u]) continue;
      const auto lo = static_cast<Scalar>(box.lo[u]), length = static_cast<Scalar>(box.hi[u] - box.lo[u]);
      x[a] -= length * std::floor((x[a] - lo) / length);
      if (x[a] < lo) x[a] += length;  // (x - lo) / length rounded up to an integer
      if (!(x[a] < lo + length)) x[a] = lo;  // x - lo a hair below a multiple of the length
    }
}

template PeriodicBox<1> parse_periodic<1>(const std::string&, const std::string&);
template PeriodicBox<2> parse_periodic<2>(const std::string&, const std::string&);
template PeriodicBox<3> parse_periodic<3>(const std::string&, const std::string&);
#define MFV_INSTANTIATE(D, S) \
  template ParticleSet<D, S> with_periodic_images<D, S>(const ParticleSet<D, S>&, const PeriodicBox<D>&, S, const std::string&, \
                                                         std::vector<Index>*);                                             \
  template void wrap_into_box<D, S>(ParticleSet<D, S>&, const PeriodicBox<D>&);
MFV_INSTANTIATE(1, double)
MFV_INSTANTIATE(2, double)
MFV_INSTANTIATE(3, double)
MFV_INSTANTIATE(1, long double)
MFV_INSTANTIATE(2, long double)
MFV_INSTANTIATE(3, long double)
#undef MFV_INSTANTIATE

}  // namespace mfv
