#include "mfv/verify/schemes/evaluate.hpp"

#include "mfv/core/error.hpp"
#include "mfv/verify/schemes/external.hpp"
#include "mfv/verify/schemes/registry.hpp"

#include <fmt/format.h>

#include <numeric>

namespace mfv::verify {

namespace {

template <int Dim>
Evaluation<Dim, Real> evaluate_external(const ExternalSpec& ext, const Scheme<Dim, Real>& scheme,
                                        const ParticleSet<Dim, Real>& particles, const NeighborLists& neighbors,
                                        const Kernel& kernel, const Smoothing<Real>& h, const EvaluationRequest& request, Real cond_max,
                                        const std::string& what) {
  if (request.fallback != Fallback::none) throw InputError("external scheme '" + ext.name + "': a fallback applies to rsphK/rdsphK only");
  const auto& f = particles.field(request.field);
  std::vector<Vec<Dim, Real>> prior;
  if (ext.needs_prior_gradient) {
    const auto names = prior_gradient_columns<Dim>(request.field);
    prior.assign(particles.size(), Vec<Dim, Real>::Zero());
    for (int a = 0; a < Dim; ++a) {
      const auto& col = particles.field(names[static_cast<std::size_t>(a)]);
      for (std::size_t j = 0; j < particles.size(); ++j) prior[j][a] = col[j];
    }
  }
  std::vector<std::string> names;
  Evaluation<Dim, Real> ev;
  ev.outputs = scheme.outputs();
  for (const auto& o : ev.outputs) names.push_back(o.name);
  const auto v = run_external<Dim>(ext, protocol_particles<Dim>(particles, f, ext.needs_prior_gradient ? &prior : nullptr),
                                   kernel.name(), h, names, what);
  ev.targets = request.targets.empty() ? particles.fluid_indices() : request.targets;
  for (const Index i : ev.targets) {
    if (i >= particles.size())
      throw InputError(fmt::format("target {} does not exist ({} particles)", i, particles.size()));
    if (particles.is_wall(i)) throw InputError(fmt::format("target {} is a wall particle (kind wall): walls are never evaluated", i));
    Diagnostics<Real> d;
    d.cond = v.cond[i];
    d.status = std::max(v.status[i], classify(v.status[i] == SolveStatus::singular, v.cond[i], cond_max));
    const auto nb = neighbors.of(i);
    d.n_neighbors = static_cast<int>(nb.size());
    d.n_same_side = 0;
    for (const Index j : nb) d.n_same_side += particles.sides[j] == particles.sides[i];
    ev.diagnostics.push_back(d);
    for (std::size_t o = 0; o < ev.outputs.size(); ++o)
      ev.values.push_back(d.status == SolveStatus::ok ? v.values[i][o] : std::numeric_limits<Real>::quiet_NaN());
  }
  return ev;
}

}  // namespace

template <int Dim>
Evaluation<Dim, Real> evaluate_scheme(const std::string& name, const ParticleSet<Dim, Real>& particles,
                                      const NeighborLists& neighbors, const Kernel& kernel, const Smoothing<Real>& h,
                                      const EvaluationRequest& request, Real cond_max, const std::string& what) {
  const auto scheme = find_scheme<Dim>(name);
  if (!scheme) throw InputError(fmt::format("scheme '{}' has no {}D", name, Dim));
  check_kernel_supports(kernel, scheme->kernel_order(), scheme->name());
  if (const auto* ext = find_external(name))
    return evaluate_external<Dim>(*ext, *scheme, particles, neighbors, kernel, h, request, cond_max, what);
  return evaluate(*scheme, particles, neighbors, kernel, h, request, cond_max);
}

template Evaluation<1, Real> evaluate_scheme<1>(const std::string&, const ParticleSet<1, Real>&, const NeighborLists&, const Kernel&,
                                                const Smoothing<Real>&, const EvaluationRequest&, Real, const std::string&);
template Evaluation<2, Real> evaluate_scheme<2>(const std::string&, const ParticleSet<2, Real>&, const NeighborLists&, const Kernel&,
                                                const Smoothing<Real>&, const EvaluationRequest&, Real, const std::string&);
template Evaluation<3, Real> evaluate_scheme<3>(const std::string&, const ParticleSet<3, Real>&, const NeighborLists&, const Kernel&,
                                                const Smoothing<Real>&, const EvaluationRequest&, Real, const std::string&);

}  // namespace mfv::verify
