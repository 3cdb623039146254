#include "mfv/schemes/stencil.hpp"

#include "mfv/core/error.hpp"
#include "mfv/core/format.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <stdexcept>

namespace mfv {

template <int Dim, typename Scalar>
int Stencil<Dim, Scalar>::n_same_side() const {
  return static_cast<int>(std::count(same_side.begin(), same_side.end(), char(1)));
}

template <int Dim, typename Scalar>
void build_stencil(const ParticleSet<Dim, Scalar>& particles, const NeighborLists& neighbors,
                   const Kernel& kernel, const std::type_identity_t<Smoothing<Scalar>>& smoothing, Index i,
                   int max_order, Stencil<Dim, Scalar>& out) {
  const auto nb = neighbors.of(i);
  const bool variable = smoothing.per_particle;
  const Scalar h = variable ? particles.h[i] : smoothing.h;
  out.i = i;
  out.h = h;
  out.mode = smoothing.mode;
  out.per_particle = variable;
  out.normalisation = kernel.normalisation<Dim, Scalar>();
  out.max_order = max_order;
  out.n_terms = n_taylor_terms(Dim, max_order);
  out.side_i = particles.sides[i];
  out.j.assign(nb.begin(), nb.end());
  out.rho.resize(nb.size());
  out.volume.resize(nb.size());
  out.same_side.resize(nb.size());
  out.side.resize(nb.size());
  out.psi_values.resize(nb.size() * static_cast<std::size_t>(out.n_terms));
  out.h_j.clear();
  const auto& xi = particles.positions[i];
  for (std::size_t k = 0; k < nb.size(); ++k) {
    const Index j = nb[k];
    out.rho[k] = (particles.positions[j] - xi) / h;
    out.volume[k] = particles.volumes[j];
    out.same_side[k] = particles.sides[j] == out.side_i ? 1 : 0;
    out.side[k] = particles.sides[j];
    if (j == i) out.self = k;
    if (variable) out.h_j.push_back(particles.h[j]);
  }
  const auto n_terms = static_cast<std::size_t>(out.n_terms);
  kernel.visit([&](auto k) {
    using Profile = decltype(k);
    if (!variable || smoothing.mode == HMode::gather) {
      for (std::size_t e = 0; e < nb.size(); ++e)
        kernels::derivative_table<Profile, Dim, Scalar>(
            out.rho[e], max_order, std::span<Scalar>(out.psi_values.data() + e * n_terms, n_terms));
      return;
    }
    // The pair kernel's derivatives at H (h_j, or (h_i + h_j) / 2), in the frame of h_i: the
    // table at x_ij / H, term t times (h_i / H)^(Dim + |t|); average: half of that plus half
    // of the gather table.
    // (Kernel derivatives go up to order 3: at most n_taylor_terms(3, 3) = 20 terms.)
    constexpr std::size_t most = 20;
    if (n_terms > most || max_order > 3) throw std::logic_error("build_stencil: kernel derivatives above order 3");
    std::array<int, most> order_of{};
    for (int p = 0, t = 0; p <= max_order; ++p)
      for (; t < n_taylor_terms(Dim, p); ++t) order_of[static_cast<std::size_t>(t)] = p;
    std::array<Scalar, most> other{};
    std::array<Scalar, 4> power{};
    for (std::size_t e = 0; e < nb.size(); ++e) {
      const std::span<Scalar> psi(out.psi_values.data() + e * n_terms, n_terms);
      const Scalar hj = out.h_j[e];
      const Scalar H = smoothing.mode == HMode::mean ? (h + hj) / 2 : hj;
      kernels::derivative_table<Profile, Dim, Scalar>(Vec<Dim, Scalar>((particles.positions[nb[e]] - xi) / H), max_order,
                                                      std::span<Scalar>(other.data(), n_terms));
      const Scalar ratio = h / H;
      power[0] = ratio;
      for (int a = 1; a < Dim; ++a) power[0] *= ratio;
      for (int p = 1; p <= max_order; ++p) power[static_cast<std::size_t>(p)] = power[static_cast<std::size_t>(p) - 1] * ratio;
      for (std::size_t t = 0; t < n_terms; ++t) other[t] *= power[static_cast<std::size_t>(order_of[t])];
      if (smoothing.mode == HMode::average) {
        kernels::derivative_table<Profile, Dim, Scalar>(out.rho[e], max_order, psi);
        for (std::size_t t = 0; t < n_terms; ++t) psi[t] = (psi[t] + other[t]) / 2;
      } else {
        std::copy_n(other.begin(), n_terms, psi.begin());
      }
    }
  });
}

template <int Dim, typename Scalar>
std::vector<Scalar> support_radii(const ParticleSet<Dim, Scalar>& particles, const Kernel& kernel) {
  if (particles.h.size() != particles.size())
    throw InputError(particles.h.empty() ? std::string("per-particle h: the particles have no 'h' column")
                                         : "per-particle h: " + std::to_string(particles.h.size()) + " smoothing lengths for " +
                                               std::to_string(particles.size()) + " particles");
  std::vector<Scalar> radii(particles.size());
  for (std::size_t j = 0; j < particles.size(); ++j) {
    const Scalar hj = particles.h[j];
    if (!(hj > Scalar(0)) || !std::isfinite(hj))
      throw InputError("per-particle h: h of particle " + std::to_string(j) + " is " + format_roundtrip(hj) + ", not a positive finite number");
    radii[j] = Scalar(kernel.support()) * hj;
  }
  return radii;
}

template <int Dim, typename Scalar>
NeighborLists find_neighbors_for(const ParticleSet<Dim, Scalar>& particles, const Kernel& kernel,
                                 const std::type_identity_t<Smoothing<Scalar>>& smoothing, std::span<const Index> targets) {
  if (!smoothing.per_particle) {
    const Scalar radius = Scalar(kernel.support()) * smoothing.h;
    return targets.empty() ? find_neighbors<Dim, Scalar>(particles.positions, radius)
                           : find_neighbors_of<Dim, Scalar>(particles.positions, radius, targets);
  }
  const auto radii = support_radii(particles, kernel);
  return targets.empty() ? find_neighbors<Dim, Scalar>(particles.positions, radii, smoothing.mode)
                         : find_neighbors_of<Dim, Scalar>(particles.positions, radii, smoothing.mode, targets);
}

template struct Stencil<1, double>;
template struct Stencil<2, double>;
template struct Stencil<3, double>;
template struct Stencil<1, long double>;
template struct Stencil<2, long double>;
template struct Stencil<3, long double>;
#define MFV_STENCIL(D, S)                                                                                          \
  template void build_stencil<D, S>(const ParticleSet<D, S>&, const NeighborLists&, const Kernel&, const Smoothing<S>&, \
                                    Index, int, Stencil<D, S>&);                                                    \
  template std::vector<S> support_radii<D, S>(const ParticleSet<D, S>&, const Kernel&);                            \
  template NeighborLists find_neighbors_for<D, S>(const ParticleSet<D, S>&, const Kernel&, const Smoothing<S>&,      \
                                                  std::span<const Index>);
MFV_STENCIL(1, double)
MFV_STENCIL(2, double)
MFV_STENCIL(3, double)
MFV_STENCIL(1, long double)
MFV_STENCIL(2, long double)
MFV_STENCIL(3, long double)
#undef MFV_STENCIL

}  // namespace mfv
