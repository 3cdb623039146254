#include "mfv/verify/checks/same_as.hpp"

#include "value_comparison.hpp"

#include "mfv/core/error.hpp"
#include "mfv/core/format.hpp"
#include "mfv/core/parallel.hpp"
#include "mfv/schemes/stencil.hpp"
#include "mfv/verify/schemes/registry.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <limits>

namespace mfv::verify {

namespace {

using namespace detail;

/// For each output of the scheme, the index of the same derivative among the built-in's outputs.
template <int Dim>
std::vector<std::size_t> matching_outputs(const Scheme<Dim, Real>& scheme, const Scheme<Dim, Real>& builtin) {
  const auto user_outputs = scheme.outputs(), ref_outputs = builtin.outputs();
  std::vector<std::size_t> ref_index;
  for (const auto& a : user_outputs) {
    const auto it = std::find(ref_outputs.begin(), ref_outputs.end(), a);
    if (it == ref_outputs.end())
      throw InputError(fmt::format("scheme '{}' claims to equal '{}', which has no output {} in {}D", scheme.name(), builtin.name(),
                                   a.name, Dim));
    ref_index.push_back(static_cast<std::size_t>(it - ref_outputs.begin()));
  }
  return ref_index;
}

/// The scheme's values and diagnostics on the field f (prior gradient g) at every particle: one
/// subprocess call for an external scheme, else evaluate() per particle.
template <int Dim>
UserValues<Dim> evaluate_user(const Setup<Dim>& s, const Scheme<Dim, Real>& scheme, const ExternalSpec* ext,
                              const std::vector<Real>& f, const std::vector<Vec<Dim, Real>>& g) {
  const std::size_t n = s.particles.size(), n_out = scheme.outputs().size();
  UserValues<Dim> user{std::vector<std::vector<Real>>(n, std::vector<Real>(n_out)), std::vector<Diagnostics<Real>>(n)};
  if (ext) {
    const auto v = run_external<Dim>(*ext, with_field(s, f, ext->needs_prior_gradient ? &g : nullptr), s.kernel.name(), s.smoothing,
                                     output_names<Dim>(scheme.outputs()),
                                     fmt::format("case {}, kernel {}, smooth field", s.spec.name, s.kernel.name()));
    for (std::size_t i = 0; i < n; ++i) {
      user.values[i] = v.values[i];
      user.diagnostics[i].cond = v.cond[i];
      user.diagnostics[i].status = v.status[i];
    }
    return user;
  }
  ExceptionCollector errors;
#pragma omp parallel
  {
    Stencil<Dim, Real> st;
#pragma omp for schedule(dynamic, 16)
    for (long ii = 0; ii < static_cast<long>(s.n_originals); ++ii)  // the images are not judged
      errors.run(ii, [&] {
        const auto i = static_cast<std::size_t>(ii);
        build_stencil(s.particles, s.neighbors, s.kernel, s.smoothing, static_cast<Index>(i), scheme.kernel_order(), st);
        SchemeInput<Dim, Real> in{st, f, std::nullopt};
        if (scheme.needs_prior_gradient()) in.prior_gradient = g[i];
        user.diagnostics[i] = scheme.evaluate(in, user.values[i]);
      });
  }
  errors.rethrow();
  return user;
}

}  // namespace

template <int Dim>
std::vector<CheckResult> same_as_check(const Setup<Dim>& s, const Scheme<Dim, Real>& scheme, const ExternalSpec* ext,
                                       const std::string& builtin_name, const Tolerance& tol) {
  const auto builtin = make_scheme<Dim, Real>(builtin_name);
  const auto ref_index = matching_outputs<Dim>(scheme, *builtin);
  std::vector<Real> f;
  std::vector<Vec<Dim, Real>> g;
  smooth_field(s, f, g);
  const auto aw = all_weights(s, *builtin);
  const auto user = evaluate_user<Dim>(s, scheme, ext, f, g);
  const auto units = compare_values<Dim>(s, scheme.name(), *builtin, ref_index, aw, user, f, g, tol,
                                         static_cast<Real>(scheme_epsilon(scheme.name())));
  return unit_results<Dim>(s, "same-as", unit_id("same-as", s.spec.name, s.kernel.name(), scheme.name()), scheme.name(),
                           output_names<Dim>(scheme.outputs()), units,
                           fmt::format("differs from {} (which it claims to equal)", builtin_name),
                           fmt::format("equals {}", builtin_name));
}

template std::vector<CheckResult> same_as_check<1>(const Setup<1>&, const Scheme<1, Real>&, const ExternalSpec*, const std::string&,
                                                   const Tolerance&);
template std::vector<CheckResult> same_as_check<2>(const Setup<2>&, const Scheme<2, Real>&, const ExternalSpec*, const std::string&,
                                                   const Tolerance&);
template std::vector<CheckResult> same_as_check<3>(const Setup<3>&, const Scheme<3, Real>&, const ExternalSpec*, const std::string&,
                                                   const Tolerance&);

}  // namespace mfv::verify
