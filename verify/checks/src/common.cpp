#include "common.hpp"

#include "mfv/core/parallel.hpp"
#include "mfv/schemes/stencil.hpp"
#include "mfv/verify/schemes/external.hpp"

namespace mfv::verify::detail {

template <int Dim>
AllWeights<Dim> all_weights(const Setup<Dim>& s, const Scheme<Dim, Real>& scheme, const std::vector<Index>* targets) {
  AllWeights<Dim> out;
  out.w.resize(s.particles.size());
  out.d.resize(s.particles.size());
  const Real cond_max = default_cond_max<Real>();
  const auto n = static_cast<long>(targets ? targets->size() : s.n_originals);
  ExceptionCollector errors;
#pragma omp parallel
  {
    Stencil<Dim, Real> st;
#pragma omp for schedule(dynamic, 16)
    for (long ii = 0; ii < n; ++ii) {
      errors.run(ii, [&] {
        const auto i = targets ? static_cast<std::size_t>((*targets)[static_cast<std::size_t>(ii)]) : static_cast<std::size_t>(ii);
        build_stencil(s.particles, s.neighbors, s.kernel, s.smoothing, static_cast<Index>(i), scheme.kernel_order(), st);
        auto d = scheme.weights(st, out.w[i]);
        d.status = std::max(d.status, classify(d.status == SolveStatus::singular, d.cond, cond_max));
        d.n_neighbors = static_cast<int>(st.size());
        d.n_same_side = st.n_same_side();
        out.d[i] = d;
      });
    }
  }
  errors.rethrow();
  return out;
}


template <int Dim>
ParticleSet<Dim, Real> with_field(const Setup<Dim>& s, const std::vector<Real>& f, const std::vector<Vec<Dim, Real>>* prior) {
  return protocol_particles<Dim>(s.particles, f, prior);
}

template AllWeights<1> all_weights<1>(const Setup<1>&, const Scheme<1, Real>&, const std::vector<Index>*);
template AllWeights<2> all_weights<2>(const Setup<2>&, const Scheme<2, Real>&, const std::vector<Index>*);
template AllWeights<3> all_weights<3>(const Setup<3>&, const Scheme<3, Real>&, const std::vector<Index>*);
template ParticleSet<1, Real> with_field<1>(const Setup<1>&, const std::vector<Real>&, const std::vector<Vec<1, Real>>*);
template ParticleSet<2, Real> with_field<2>(const Setup<2>&, const std::vector<Real>&, const std::vector<Vec<2, Real>>*);
template ParticleSet<3, Real> with_field<3>(const Setup<3>&, const std::vector<Real>&, const std::vector<Vec<3, Real>>*);

}  // namespace mfv::verify::detail
