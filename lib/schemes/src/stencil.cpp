#include "mfv/schemes/stencil.hpp"

#include <algorithm>

namespace mfv {

template <int Dim, typename Scalar>
int Stencil<Dim, Scalar>::n_same_side() const {
  return static_cast<int>(std::count(same_side.begin(), same_side.end(), char(1)));
}

template <int Dim, typename Scalar>
void build_stencil(const ParticleSet<Dim, Scalar>& particles, const NeighborLists& neighbors,
                   const Kernel& kernel, Scalar h, Index i, int max_order,
                   Stencil<Dim, Scalar>& out) {
  const auto nb = neighbors.of(i);
  out.i = i;
  out.h = h;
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
  const auto& xi = particles.positions[i];
  for (std::size_t k = 0; k < nb.size(); ++k) {
    const Index j = nb[k];
    out.rho[k] = (particles.positions[j] - xi) / h;
    out.volume[k] = particles.volumes[j];
    out.same_side[k] = particles.sides[j] == out.side_i ? 1 : 0;
    out.side[k] = particles.sides[j];
    if (j == i) out.self = k;
  }
  kernel.visit([&](auto k) {
    using Profile = decltype(k);
    const auto n_terms = static_cast<std::size_t>(out.n_terms);
    for (std::size_t e = 0; e < nb.size(); ++e)
      kernels::derivative_table<Profile, Dim, Scalar>(
          out.rho[e], max_order, std::span<Scalar>(out.psi_values.data() + e * n_terms, n_terms));
  });
}

template struct Stencil<1, double>;
template struct Stencil<2, double>;
template struct Stencil<3, double>;
template struct Stencil<1, long double>;
template struct Stencil<2, long double>;
template struct Stencil<3, long double>;
template void build_stencil<1, double>(const ParticleSet<1, double>&, const NeighborLists&, const Kernel&, double, Index, int, Stencil<1, double>&);
template void build_stencil<2, double>(const ParticleSet<2, double>&, const NeighborLists&, const Kernel&, double, Index, int, Stencil<2, double>&);
template void build_stencil<3, double>(const ParticleSet<3, double>&, const NeighborLists&, const Kernel&, double, Index, int, Stencil<3, double>&);
template void build_stencil<1, long double>(const ParticleSet<1, long double>&, const NeighborLists&, const Kernel&, long double, Index, int, Stencil<1, long double>&);
template void build_stencil<2, long double>(const ParticleSet<2, long double>&, const NeighborLists&, const Kernel&, long double, Index, int, Stencil<2, long double>&);
template void build_stencil<3, long double>(const ParticleSet<3, long double>&, const NeighborLists&, const Kernel&, long double, Index, int, Stencil<3, long double>&);

}  // namespace mfv
