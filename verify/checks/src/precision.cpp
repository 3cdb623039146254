#include "mfv/verify/checks/precision.hpp"

#include "value_comparison.hpp"

#include "mfv/batch/batch.hpp"
#include "mfv/geometry/classify.hpp"
#include "mfv/neighbors/neighbor_lists.hpp"

#include <fmt/format.h>

#include <limits>
#include <numeric>

namespace mfv::verify {

namespace {

using namespace detail;

/// The case's particles in double, with the field f (and its prior gradient) as columns.
template <int Dim>
ParticleSet<Dim, double> double_set(const Setup<Dim>& s, const std::vector<Real>& f, const std::vector<Vec<Dim, Real>>& g) {
  ParticleSet<Dim, double> p;
  for (std::size_t j = 0; j < s.particles.size(); ++j)
    p.add(s.particles.positions[j].template cast<double>(), static_cast<double>(s.particles.volumes[j]), s.particles.sides[j]);
  p.sides_given = true;
  for (const Real hj : s.particles.h) p.h.push_back(static_cast<double>(hj));
  auto& col = p.set_field("f");
  for (std::size_t j = 0; j < f.size(); ++j) col[j] = static_cast<double>(f[j]);
  const auto names = prior_gradient_columns<Dim>("f");
  for (int a = 0; a < Dim; ++a) {
    auto& c = p.set_field(names[static_cast<std::size_t>(a)]);
    for (std::size_t j = 0; j < g.size(); ++j) c[j] = static_cast<double>(g[j][a]);
  }
  return p;
}

/// An evaluation in double, as values and diagnostics in the reference scalar, by particle (n of them).
template <int Dim>
UserValues<Dim> widened(const Evaluation<Dim, double>& e, std::size_t n) {
  const std::size_t n_out = e.outputs.size();
  UserValues<Dim> out{std::vector<std::vector<Real>>(n, std::vector<Real>(n_out)), std::vector<Diagnostics<Real>>(n)};
  for (std::size_t t = 0; t < e.targets.size(); ++t) {
    const auto i = static_cast<std::size_t>(e.targets[t]);
    for (std::size_t c = 0; c < n_out; ++c) out.values[i][c] = static_cast<Real>(e.value(t, c));
    out.diagnostics[i].cond = static_cast<Real>(e.diagnostics[t].cond);
    out.diagnostics[i].status = e.diagnostics[t].status;
  }
  return out;
}

}  // namespace

template <int Dim>
std::vector<CheckResult> precision_check(const Setup<Dim>& s, const Scheme<Dim, Real>& scheme,
                                         const geometry::Interface<Dim>* interface, int sample, const Tolerance& tol) {
  std::vector<Real> f;
  std::vector<Vec<Dim, Real>> g;
  smooth_field(s, f, g);
  const auto targets = sample_particles(s, sample);
  const auto aw = all_weights(s, scheme, &targets);
  const auto pd = double_set(s, f, g);
  const double h = static_cast<double>(s.h), radius = double(s.kernel.support()) * h;
  Smoothing<double> smoothing(h);
  if (s.smoothing.per_particle) smoothing = Smoothing<double>::variable(s.smoothing.mode, h);
  const double cond_max = default_cond_max<double>();
  const auto names = output_names<Dim>(scheme.outputs());
  std::vector<std::size_t> same(names.size());
  std::iota(same.begin(), same.end(), std::size_t(0));
  const Real eps = std::numeric_limits<double>::epsilon();
  const std::string prefix = unit_id("precision", s.spec.name, s.kernel.name(), scheme.name());
  std::vector<CheckResult> out;
  // Double's threshold is lower than long double's (1/sqrt(eps) of each): where the long double
  // condition number is within a factor 2 of double's threshold or above it, double may rightly
  // report ill-conditioned (or singular): its own condition number differs from long double's
  // by round-off, far less than the factor.
  const auto expected_worse = [&](std::size_t i) { return aw.d[i].cond >= static_cast<Real>(cond_max) / 2; };
  const auto add = [&](const std::string& id_part, const std::string& path, const Evaluation<Dim, double>& e) {
    const auto units = compare_values<Dim>(s, scheme.name() + " (" + path + ")", scheme, same, aw, widened<Dim>(e, s.particles.size()),
                                           f, g, tol, eps, targets, expected_worse);
    const auto r = unit_results<Dim>(s, "precision", prefix + "/" + id_part, scheme.name(), names, units,
                                     "its " + path + " differs from its long double",
                                     "the " + path + " equals the long double");
    out.insert(out.end(), r.begin(), r.end());
  };
  // The generic engine, as `mfverify eval --precision double` runs it: its own search in double.
  if (!s.double_neighbors) {
    s.double_neighbors = find_neighbors_for<Dim, double>(pd, s.kernel, smoothing);
    if (interface && interface->visibility)
      s.double_neighbors = geometry::filter_by_visibility<Dim, double>(*s.double_neighbors, pd.positions, *interface);
  }
  const NeighborLists& neighbors = *s.double_neighbors;
  const auto dscheme = make_scheme<Dim, double>(scheme.name());
  EvaluationRequest request;
  request.targets = targets;
  add("double-generic", "double generic engine", evaluate<Dim, double>(*dscheme, pd, neighbors, s.kernel, smoothing, request, cond_max));
  // The batch engine uses every neighbour within the radius: not for visibility-filtered lists,
  // nor for per-particle h (it knows one h).
  if (batch_supports(scheme.name()) && !(interface && interface->visibility) && !s.smoothing.per_particle) {
    const BatchGrid<Dim, double> grid(pd, radius);
    add("double-batch", "double batch engine", evaluate_batch<Dim, double>(scheme.name(), grid, pd.field("f"), s.kernel, h, cond_max));
  }
  return out;
}

template std::vector<CheckResult> precision_check<1>(const Setup<1>&, const Scheme<1, Real>&, const geometry::Interface<1>*,
                                                     int, const Tolerance&);
template std::vector<CheckResult> precision_check<2>(const Setup<2>&, const Scheme<2, Real>&, const geometry::Interface<2>*,
                                                     int, const Tolerance&);
template std::vector<CheckResult> precision_check<3>(const Setup<3>&, const Scheme<3, Real>&, const geometry::Interface<3>*,
                                                     int, const Tolerance&);

}  // namespace mfv::verify
