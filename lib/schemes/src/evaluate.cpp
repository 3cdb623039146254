#include "mfv/core/error.hpp"
#include "mfv/core/parallel.hpp"
#include "mfv/schemes/scheme.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numeric>
#include <stdexcept>

namespace mfv {

template <int Dim, typename Scalar>
std::size_t Evaluation<Dim, Scalar>::n_not_ok() const {
  std::size_t n = 0;
  for (const auto& d : diagnostics) n += d.status != SolveStatus::ok;
  return n;
}

template <int Dim, typename Scalar>
std::size_t Evaluation<Dim, Scalar>::n_fallback() const {
  std::size_t n = 0;
  for (const auto& d : diagnostics) n += d.fallback > 0;
  return n;
}

namespace {

template <int Dim, typename Scalar>
void check_smoothing(const ParticleSet<Dim, Scalar>& particles, const Kernel& kernel, const Smoothing<Scalar>& h) {
  if (h.per_particle) (void)support_radii(particles, kernel);
  else if (!(h.h > Scalar(0)) || !std::isfinite(h.h)) throw InputError("h must be positive and finite");
}

}  // namespace

template <int Dim, typename Scalar>
void check_targets(const ParticleSet<Dim, Scalar>& particles, std::span<const Index> targets) {
  for (const Index t : targets) {
    if (t >= particles.size())
      throw InputError("target particle " + std::to_string(t) + " does not exist (the set has " +
                       std::to_string(particles.size()) + " particles, indices from 0)");
    if (particles.is_wall(t))
      throw InputError("target particle " + std::to_string(t) + " is a wall particle (kind wall): walls are neighbours, never evaluated");
  }
}

template <int Dim, typename Scalar>
Evaluation<Dim, Scalar> evaluate(const Scheme<Dim, Scalar>& scheme, const ParticleSet<Dim, Scalar>& particles,
                                 const NeighborLists& neighbors, const Kernel& kernel,
                                 const std::type_identity_t<Smoothing<Scalar>>& h, const EvaluationRequest& request,
                                 std::type_identity_t<Scalar> cond_max) {
  check_kernel_supports(kernel, scheme.kernel_order(), scheme.name());
  check_smoothing(particles, kernel, h);
  if (neighbors.size() != particles.size())
    throw InputError("neighbour lists do not belong to this particle set");
  const std::vector<Scalar>& field = particles.field(request.field);
  std::vector<const std::vector<Scalar>*> prior;
  if (scheme.needs_prior_gradient()) {
    for (const auto& column : prior_gradient_columns<Dim>(request.field)) {
      if (!particles.find_field(column))
        throw InputError("scheme " + scheme.name() + " needs the prior gradient of field '" + request.field +
                         "' in column '" + column +
                         "' (the seed's DSPH uses the exact gradient; dsph-fixed needs no prior)");
      prior.push_back(&particles.field(column));
    }
  }
  Evaluation<Dim, Scalar> ev;
  ev.outputs = scheme.outputs();
  ev.targets = request.targets.empty() ? particles.fluid_indices() : request.targets;
  if (ev.targets.empty()) throw InputError("every particle is a wall particle (kind wall): there is nothing to evaluate");
  check_targets(particles, ev.targets);
  const std::size_t n_out = ev.outputs.size();
  ev.values.assign(ev.targets.size() * n_out, std::numeric_limits<Scalar>::quiet_NaN());
  ev.diagnostics.resize(ev.targets.size());
  std::vector<std::unique_ptr<Scheme<Dim, Scalar>>> chain;
  if (request.fallback == Fallback::lower_order) {
    chain = lower_order_chain<Dim, Scalar>(scheme.name());
    for (const auto& fb : chain) {
      const auto outs = fb->outputs();
      if (outs.size() > n_out || !std::equal(outs.begin(), outs.end(), ev.outputs.begin()))
        throw std::logic_error("fallback " + fb->name() + ": its outputs are not the first outputs of " + scheme.name());
      check_kernel_supports(kernel, fb->kernel_order(), fb->name());
      ev.fallback_schemes.push_back(fb->name());
      ev.fallback_outputs.push_back(outs.size());
    }
    ev.primary.resize(ev.targets.size());
  }
  // One target per iteration, each with its own stencil: the results do not depend on the
  // thread count or the schedule.
  ExceptionCollector errors;
  const auto n_targets = static_cast<long>(ev.targets.size());
#pragma omp parallel
  {
    Stencil<Dim, Scalar> stencil;
    std::vector<Scalar> buffer(n_out);
#pragma omp for schedule(dynamic, 64)
    for (long tt = 0; tt < n_targets; ++tt)
      errors.run(tt, [&] {
        const auto t = static_cast<std::size_t>(tt);
        const Index i = ev.targets[t];
        // One scheme at particle i: its values in out (NaN unless ok) and its classified diagnostics.
        const auto run = [&](const Scheme<Dim, Scalar>& s, std::span<Scalar> out) {
          build_stencil(particles, neighbors, kernel, h, i, s.kernel_order(), stencil);
          SchemeInput<Dim, Scalar> in{stencil, std::span<const Scalar>(field), std::nullopt};
          if (!prior.empty()) {
            Vec<Dim, Scalar> g;
            for (int a = 0; a < Dim; ++a) g[a] = (*prior[static_cast<std::size_t>(a)])[i];
            in.prior_gradient = g;
          }
          Diagnostics<Scalar> d = s.evaluate(in, out);
          d.n_neighbors = static_cast<int>(stencil.size());
          d.n_same_side = stencil.n_same_side();
          d.status = std::max(d.status, classify(d.status == SolveStatus::singular, d.cond, cond_max));
          bool finite = true;
          for (const Scalar v : out) finite = finite && std::isfinite(v);
          if (!finite && d.status == SolveStatus::ok) d.status = SolveStatus::singular;
          if (d.status != SolveStatus::ok)
            for (auto& v : out) v = std::numeric_limits<Scalar>::quiet_NaN();
          return d;
        };
        std::span<Scalar> out(ev.values.data() + t * n_out, n_out);
        Diagnostics<Scalar> d = run(scheme, out);
        if (!chain.empty()) ev.primary[t] = d;
        // The fallback chain, in order, only where the scheme itself failed; the first that is
        // ok gives the values of its outputs (the first ones), the rest stay NaN.
        for (std::size_t k = 0; d.status != SolveStatus::ok && k < chain.size(); ++k) {
          std::span<Scalar> fout(buffer.data(), ev.fallback_outputs[k]);
          const Diagnostics<Scalar> fd = run(*chain[k], fout);
          if (fd.status != SolveStatus::ok) continue;
          std::copy(fout.begin(), fout.end(), out.begin());
          d = fd;
          d.fallback = static_cast<int>(k + 1);
        }
        ev.diagnostics[t] = d;
      });
  }
  errors.rethrow();
  return ev;
}

template <int Dim, typename Scalar>
Evaluation<Dim, Scalar> evaluate(const Scheme<Dim, Scalar>& scheme, const ParticleSet<Dim, Scalar>& particles,
                                 const Kernel& kernel, const std::type_identity_t<Smoothing<Scalar>>& h,
                                 const EvaluationRequest& request, std::type_identity_t<Scalar> cond_max) {
  check_smoothing(particles, kernel, h);
  const auto neighbors = find_neighbors_for<Dim, Scalar>(particles, kernel, h, request.targets);
  return evaluate(scheme, particles, neighbors, kernel, h, request, cond_max);
}

template struct Evaluation<1, double>;
template struct Evaluation<2, double>;
template struct Evaluation<3, double>;
template struct Evaluation<1, long double>;
template struct Evaluation<2, long double>;
template struct Evaluation<3, long double>;
template void check_targets<1, double>(const ParticleSet<1, double>&, std::span<const Index>);
template void check_targets<2, double>(const ParticleSet<2, double>&, std::span<const Index>);
template void check_targets<3, double>(const ParticleSet<3, double>&, std::span<const Index>);
template void check_targets<1, long double>(const ParticleSet<1, long double>&, std::span<const Index>);
template void check_targets<2, long double>(const ParticleSet<2, long double>&, std::span<const Index>);
template void check_targets<3, long double>(const ParticleSet<3, long double>&, std::span<const Index>);
template Evaluation<1, double> evaluate<1, double>(const Scheme<1, double>&, const ParticleSet<1, double>&, const NeighborLists&, const Kernel&, const Smoothing<double>&, const EvaluationRequest&, double);
template Evaluation<2, double> evaluate<2, double>(const Scheme<2, double>&, const ParticleSet<2, double>&, const NeighborLists&, const Kernel&, const Smoothing<double>&, const EvaluationRequest&, double);
template Evaluation<3, double> evaluate<3, double>(const Scheme<3, double>&, const ParticleSet<3, double>&, const NeighborLists&, const Kernel&, const Smoothing<double>&, const EvaluationRequest&, double);
template Evaluation<1, long double> evaluate<1, long double>(const Scheme<1, long double>&, const ParticleSet<1, long double>&, const NeighborLists&, const Kernel&, const Smoothing<long double>&, const EvaluationRequest&, long double);
template Evaluation<2, long double> evaluate<2, long double>(const Scheme<2, long double>&, const ParticleSet<2, long double>&, const NeighborLists&, const Kernel&, const Smoothing<long double>&, const EvaluationRequest&, long double);
template Evaluation<3, long double> evaluate<3, long double>(const Scheme<3, long double>&, const ParticleSet<3, long double>&, const NeighborLists&, const Kernel&, const Smoothing<long double>&, const EvaluationRequest&, long double);
template Evaluation<1, double> evaluate<1, double>(const Scheme<1, double>&, const ParticleSet<1, double>&, const Kernel&, const Smoothing<double>&, const EvaluationRequest&, double);
template Evaluation<2, double> evaluate<2, double>(const Scheme<2, double>&, const ParticleSet<2, double>&, const Kernel&, const Smoothing<double>&, const EvaluationRequest&, double);
template Evaluation<3, double> evaluate<3, double>(const Scheme<3, double>&, const ParticleSet<3, double>&, const Kernel&, const Smoothing<double>&, const EvaluationRequest&, double);
template Evaluation<1, long double> evaluate<1, long double>(const Scheme<1, long double>&, const ParticleSet<1, long double>&, const Kernel&, const Smoothing<long double>&, const EvaluationRequest&, long double);
template Evaluation<2, long double> evaluate<2, long double>(const Scheme<2, long double>&, const ParticleSet<2, long double>&, const Kernel&, const Smoothing<long double>&, const EvaluationRequest&, long double);
template Evaluation<3, long double> evaluate<3, long double>(const Scheme<3, long double>&, const ParticleSet<3, long double>&, const Kernel&, const Smoothing<long double>&, const EvaluationRequest&, long double);

}  // namespace mfv
