// Internal to the checks: what several check types share (effective weights at every particle,
// the test monomials and their derivatives, the round-off tolerance, the particle set an
// external scheme receives). Not installed.
#pragma once

#include "mfv/core/multi_index.hpp"
#include "mfv/core/types.hpp"
#include "mfv/schemes/scheme.hpp"
#include "mfv/verify/cases/setup.hpp"
#include "mfv/verify/checks/result.hpp"
#include "mfv/verify/suite/suite.hpp"

#include <cmath>
#include <limits>
#include <string>
#include <vector>

namespace mfv::verify::detail {

/// Weights and diagnostics of a scheme at every particle.
template <int Dim>
struct AllWeights {
  std::vector<Weights<Dim, Real>> w;
  std::vector<Diagnostics<Real>> d;
};

/// The scheme's effective weights at every particle of the set-up, or only at `targets` (the
/// other entries stay empty); threads over particles, the statuses classified against the
/// default cond_max.
template <int Dim>
AllWeights<Dim> all_weights(const Setup<Dim>& s, const Scheme<Dim, Real>& scheme, const std::vector<Index>* targets = nullptr);

/// The Taylor monomials m_b(x - centre) = (x - centre)^b / b! at every particle, |b| <= degree.
template <int Dim>
std::vector<std::vector<Real>> monomial_table(const Setup<Dim>& s, int degree) {
  const auto basis = taylor_basis<Dim>(degree);
  std::vector<std::vector<Real>> t(basis.size(), std::vector<Real>(s.particles.size()));
  for (std::size_t b = 0; b < basis.size(); ++b)
    for (std::size_t j = 0; j < s.particles.size(); ++j)
      t[b][j] = taylor_monomial<Dim, Real>(basis[b], Vec<Dim, Real>(s.particles.positions[j] - s.centre));
  return t;
}

/// D^a m_b(r) for the scaled monomial m_b = r^b / b!: r^(b-a) / (b-a)! when b >= a, else 0.
template <int Dim>
Real monomial_derivative(const MultiIndex<Dim>& a, const MultiIndex<Dim>& b, const Vec<Dim, Real>& r) {
  MultiIndex<Dim> d{};
  for (int c = 0; c < Dim; ++c) {
    if (b[static_cast<std::size_t>(c)] < a[static_cast<std::size_t>(c)]) return 0;
    d[static_cast<std::size_t>(c)] = b[static_cast<std::size_t>(c)] - a[static_cast<std::size_t>(c)];
  }
  return taylor_monomial<Dim, Real>(d, r);
}

/// An output applied to the scaled monomial m_b at r: sum_t c_t D^{a_t} m_b(r).
template <int Dim>
Real monomial_output(const Output<Dim>& o, const MultiIndex<Dim>& b, const Vec<Dim, Real>& r) {
  return o.exact([&](const MultiIndex<Dim>& a) { return monomial_derivative<Dim>(a, b, r); });
}

/// grad m_b(r): the first derivatives of the scaled monomial.
template <int Dim>
Vec<Dim, Real> monomial_gradient(const MultiIndex<Dim>& b, const Vec<Dim, Real>& r) {
  Vec<Dim, Real> g;
  for (int a = 0; a < Dim; ++a) g[a] = monomial_derivative<Dim>(axis_index<Dim>(a, 1), b, r);
  return g;
}

/// The name of the test field m_b in messages: "1", "m_x", "m_xy", ...
template <int Dim>
std::string monomial_label(const MultiIndex<Dim>& b) {
  return degree<Dim>(b) == 0 ? "1" : "m_" + derivative_name<Dim>(b).substr(2);
}

/// A result of one (class, output) of a (case, kernel, scheme) unit, its identity filled in:
/// id "<id_prefix>/<class>/<output>".
template <int Dim>
CheckResult class_result(const Setup<Dim>& s, const std::string& type, const std::string& id_prefix, const std::string& scheme,
                         ParticleClass cls, const std::string& output) {
  CheckResult r;
  r.type = type;
  r.case_name = s.spec.name;
  r.kernel = s.kernel.name();
  r.scheme = scheme;
  r.particle_class = to_string(cls);
  r.derivative = output;
  r.dimension = Dim;
  r.id = id_prefix + "/" + r.particle_class + "/" + r.derivative;
  return r;
}

/// The round-off tolerance of the policy (mfv/verify/suite/suite.hpp, Tolerance). eps: the unit
/// round-off of the scheme's arithmetic (scheme_epsilon: long double's for the built-ins, the
/// declared one for plugin schemes).
inline Real tolerance(const Tolerance& t, Real eps, Real cond, Real exact, Real scale) {
  return cond * eps * (Real(t.relative) * std::fabs(exact) + Real(t.absolute) * scale);
}

/// The prior gradient's share of a value's round-off scale: (max_a |prior weight_a|) (sum_a |g_a|).
/// Every prior weight of an output comes out of one solve with an error of order cond eps times
/// the largest of them, also the weights that are nearly zero (a product of sums, as for the
/// neighbours' weights). weights: the output's Dim prior weights.
template <int Dim>
Real prior_scale(const Real* weights, const Vec<Dim, Real>& g) {
  Real w = 0, sum = 0;
  for (int a = 0; a < Dim; ++a) {
    w = std::max(w, std::fabs(weights[a]));
    sum += std::fabs(g[a]);
  }
  return w * sum;
}

/// error / tolerance: 0 for an exact result, infinite for an error where nothing is allowed.
inline double ratio_of(Real err, Real allowed) {
  if (allowed > 0) return static_cast<double>(err / allowed);
  return err > 0 ? std::numeric_limits<double>::infinity() : 0;
}

/// The particle set of a case with field f (and its prior gradient f_x, ... when asked for), as an
/// external scheme receives it.
template <int Dim>
ParticleSet<Dim, Real> with_field(const Setup<Dim>& s, const std::vector<Real>& f, const std::vector<Vec<Dim, Real>>* prior);


}  // namespace mfv::verify::detail
