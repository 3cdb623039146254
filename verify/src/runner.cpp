#include "mfv/verify/runner.hpp"

#include "mfv/core/blocked_product.hpp"
#include "mfv/core/error.hpp"
#include "mfv/core/format.hpp"
#include "mfv/core/parallel.hpp"
#include "mfv/fields/polynomial.hpp"
#include "mfv/particles/csv.hpp"
#include "mfv/particles/generators.hpp"
#include "mfv/verify/canaries.hpp"
#include "mfv/verify/convergence_report.hpp"
#include "mfv/verify/references.hpp"
#include "mfv/verify/registry.hpp"
#include "mfv/verify/decomposition.hpp"
#include "mfv/verify/seed_tables.hpp"

#include "runner_internal.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fnmatch.h>
#include <limits>
#include <map>
#include <set>

#include <omp.h>

namespace mfv::verify {

using S = long double;

const char* to_string(CheckStatus s) {
  switch (s) {
    case CheckStatus::pass: return "pass";
    case CheckStatus::fail: return "fail";
    case CheckStatus::error: return "error";
  }
  return "?";
}

std::size_t RunResult::count(CheckStatus s) const {
  return static_cast<std::size_t>(std::count_if(checks.begin(), checks.end(), [&](const CheckResult& c) { return c.status == s; }));
}

int exit_code(const RunResult& r) {
  if (r.count(CheckStatus::error) > 0) return 2;
  return r.count(CheckStatus::fail) > 0 ? 1 : 0;
}

namespace {

using namespace detail;

std::vector<std::string> split_path(const std::string& id) {
  std::vector<std::string> parts;
  std::size_t start = 0;
  while (true) {
    const auto slash = id.find('/', start);
    parts.push_back(id.substr(start, slash == std::string::npos ? std::string::npos : slash - start));
    if (slash == std::string::npos) return parts;
    start = slash + 1;
  }
}

/// Filters are globs per path component ('*' stays inside a component); a filter with fewer
/// components than the id selects the whole subtree: "reproduction/*/cubic" selects every
/// reproduction check with the cubic kernel. With prefix_only, only the id's first components
/// are known (a unit of work): the filter must agree with those it has.
bool filter_matches(const std::string& filter, const std::vector<std::string>& id, bool prefix_only) {
  const auto f = split_path(filter);
  if (!prefix_only && f.size() > id.size()) return false;
  for (std::size_t k = 0; k < std::min(f.size(), id.size()); ++k)
    if (!glob(f[k], id[k])) return false;
  return true;
}

struct Selection {
  const RunOptions& options;
  bool unit(const std::vector<std::string>& prefix) const {
    std::string joined;
    for (const auto& p : prefix) joined += (joined.empty() ? "" : "/") + p;
    if (!options.only.empty() &&
        std::none_of(options.only.begin(), options.only.end(), [&](const std::string& id) { return id.rfind(joined, 0) == 0; }))
      return false;
    if (options.filters.empty()) return true;
    return std::any_of(options.filters.begin(), options.filters.end(),
                       [&](const std::string& f) { return filter_matches(f, prefix, true); });
  }
  bool result(const std::string& id) const {
    if (!options.only.empty() && std::find(options.only.begin(), options.only.end(), id) == options.only.end()) return false;
    const auto parts = split_path(id);
    return options.filters.empty() || std::any_of(options.filters.begin(), options.filters.end(),
                                                   [&](const std::string& f) { return filter_matches(f, parts, false); });
  }
};

// ---------------------------------------------------------------------------------------------
// Cases

/// What a scheme claims, per output, after the suite's overrides.
template <int Dim>
struct Claims {
  std::vector<int> degree;  ///< per output, for one polynomial (or per side when piecewise)
  bool piecewise = false;
  /// The claim that applies to a class for piecewise test fields: at interface particles only a
  /// scheme that claims piecewise reproduction promises anything.
  int for_class(std::size_t output, ParticleClass c) const {
    return c == ParticleClass::interface && !piecewise ? -1 : degree[output];
  }
};

template <int Dim>
Claims<Dim> claims_of(const Scheme<Dim, S>& scheme, const SchemeSpec* spec) {
  Claims<Dim> c;
  const auto outputs = scheme.outputs();
  for (const auto& a : outputs) c.degree.push_back(scheme.claimed_degree(a));
  c.piecewise = scheme.piecewise_by_side();
  if (!spec) return c;
  for (const auto& [name, degree] : spec->claims) {
    bool found = false;
    for (std::size_t o = 0; o < outputs.size(); ++o)
      if (derivative_name<Dim>(outputs[o]) == name) {
        c.degree[o] = degree;
        found = true;
      }
    if (!found)
      throw InputError("scheme '" + spec->name + "': claims: '" + name + "' is not an output of the scheme in " +
                       std::to_string(Dim) + "D");
  }
  if (spec->piecewise) c.piecewise = *spec->piecewise;
  return c;
}

/// Weights and diagnostics of a scheme at every particle.
template <int Dim>
struct AllWeights {
  std::vector<Weights<Dim, S>> w;
  std::vector<Diagnostics<S>> d;
};

template <int Dim>
AllWeights<Dim> all_weights(const Setup<Dim>& s, const Scheme<Dim, S>& scheme) {
  AllWeights<Dim> out;
  out.w.resize(s.particles.size());
  out.d.resize(s.particles.size());
  const S cond_max = default_cond_max<S>();
  const auto n = static_cast<long>(s.particles.size());
  ExceptionCollector errors;
#pragma omp parallel
  {
    Stencil<Dim, S> st;
#pragma omp for schedule(dynamic, 16)
    for (long ii = 0; ii < n; ++ii) {
      errors.run(ii, [&] {
        const auto i = static_cast<std::size_t>(ii);
        build_stencil(s.particles, s.neighbors, s.kernel, s.h, static_cast<Index>(i), scheme.kernel_order(), st);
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

/// The Taylor monomials m_b(x - centre) = (x - centre)^b / b! at every particle, |b| <= degree.
template <int Dim>
std::vector<std::vector<S>> monomial_table(const Setup<Dim>& s, int degree) {
  const auto basis = taylor_basis<Dim>(degree);
  std::vector<std::vector<S>> t(basis.size(), std::vector<S>(s.particles.size()));
  for (std::size_t b = 0; b < basis.size(); ++b)
    for (std::size_t j = 0; j < s.particles.size(); ++j)
      t[b][j] = taylor_monomial<Dim, S>(basis[b], Vec<Dim, S>(s.particles.positions[j] - s.centre));
  return t;
}

/// D^a m_b(r) for the scaled monomial m_b = r^b / b!: r^(b-a) / (b-a)! when b >= a, else 0.
template <int Dim>
S monomial_derivative(const MultiIndex<Dim>& a, const MultiIndex<Dim>& b, const Vec<Dim, S>& r) {
  MultiIndex<Dim> d{};
  for (int c = 0; c < Dim; ++c) {
    if (b[static_cast<std::size_t>(c)] < a[static_cast<std::size_t>(c)]) return 0;
    d[static_cast<std::size_t>(c)] = b[static_cast<std::size_t>(c)] - a[static_cast<std::size_t>(c)];
  }
  return taylor_monomial<Dim, S>(d, r);
}

/// grad m_b(r): the first derivatives of the scaled monomial.
template <int Dim>
Vec<Dim, S> monomial_gradient(const MultiIndex<Dim>& b, const Vec<Dim, S>& r) {
  Vec<Dim, S> g;
  for (int a = 0; a < Dim; ++a) {
    MultiIndex<Dim> unit{};
    unit[static_cast<std::size_t>(a)] = 1;
    g[a] = monomial_derivative<Dim>(unit, b, r);
  }
  return g;
}

/// The name of the test field m_b in messages: "1", "m_x", "m_xy", ...
template <int Dim>
std::string monomial_label(const MultiIndex<Dim>& b) {
  return degree<Dim>(b) == 0 ? "1" : "m_" + derivative_name<Dim>(b).substr(2);
}

/// eps: the unit round-off of the scheme's arithmetic (scheme_epsilon: long double's for the
/// built-ins, the declared one for plugin schemes).
S tolerance(const Tolerance& t, S eps, S cond, S exact, S scale) {
  return cond * eps * (S(t.relative) * std::fabs(exact) + S(t.absolute) * scale);
}

/// Per (class, output): the lowest failing degree and the worst ratio among claimed degrees.
struct Tally {
  int first_failure = std::numeric_limits<int>::max();
  double worst_ratio = 0;
  std::size_t particles = 0, not_evaluated = 0;
  std::string example;  ///< the first failure at the lowest failing degree
};

template <int Dim>
void emit_degree_results(const std::string& type, const Setup<Dim>& s, const std::string& scheme_name,
                         const std::vector<MultiIndex<Dim>>& outputs, const Claims<Dim>& claims,
                         const std::vector<std::vector<Tally>>& tally, int max_tested, bool class_claims,
                         const Selection& sel, std::vector<CheckResult>& out) {
  for (const auto cls : s.spec.classes) {
    const auto ci = static_cast<std::size_t>(cls);
    for (std::size_t o = 0; o < outputs.size(); ++o) {
      const Tally& t = tally[ci][o];
      if (t.particles == 0) continue;  // the class does not occur in this case
      CheckResult r;
      r.type = type;
      r.case_name = s.spec.name;
      r.kernel = s.kernel.name();
      r.scheme = scheme_name;
      r.particle_class = to_string(cls);
      r.derivative = derivative_name<Dim>(outputs[o]);
      r.dimension = Dim;
      r.id = unit_id(type, s.spec, r.kernel, scheme_name) + "/" + r.particle_class + "/" + r.derivative;
      if (!sel.result(r.id)) continue;
      r.claimed = class_claims ? claims.for_class(o, cls) : claims.degree[o];
      r.n_particles = t.particles;
      r.n_not_evaluated = t.not_evaluated;
      r.worst_ratio = t.worst_ratio;
      if (t.not_evaluated == t.particles) {
        r.status = CheckStatus::fail;
        r.achieved = -1;
        r.message = fmt::format("no particle of class {} could be evaluated ({} singular or ill-conditioned)",
                                r.particle_class, t.not_evaluated);
        out.push_back(r);
        continue;
      }
      r.achieved = t.first_failure == std::numeric_limits<int>::max() ? max_tested : t.first_failure - 1;
      r.achieved_is_lower_bound = t.first_failure == std::numeric_limits<int>::max();
      if (r.achieved < r.claimed) {
        r.status = CheckStatus::fail;
        r.message = fmt::format("{} {}D {} {}: reproduces degree {}, claims {}: {}", scheme_name, Dim, r.particle_class,
                                r.derivative, r.achieved < 0 ? std::string("none") : std::to_string(r.achieved),
                                r.claimed, t.example);
      } else {
        r.better = r.achieved > r.claimed;
      }
      out.push_back(r);
    }
  }
}

// ---------------------------------------------------------------------------------------------
// Reproduction: fields m_b(x - centre) restricted to one side, |b| <= claim + 1.

/// What one particle contributes to the tallies of its class.
struct Outcome {
  bool evaluated = false;
  std::vector<int> first_failure;  ///< per output
  std::vector<double> worst_ratio;
  std::vector<std::string> example;
  explicit Outcome(std::size_t n) : first_failure(n, std::numeric_limits<int>::max()), worst_ratio(n, 0), example(n) {}
};

/// Folds per-particle outcomes into per-class tallies, in particle order: the example a class
/// keeps for an output is that of the lowest-index particle at the lowest failing degree (so it
/// does not depend on the thread count). describe(n, o) gives the example of outcomes[n] for
/// output o; it is called only for the examples kept along the way.
template <typename Describe>
void fold(const std::vector<Outcome>& outcomes, const std::vector<ParticleClass>& classes, const std::vector<Index>& which,
          std::vector<std::vector<Tally>>& tally, const Describe& describe) {
  for (std::size_t n = 0; n < which.size(); ++n) {
    const auto& oc = outcomes[n];
    auto& tc = tally[static_cast<std::size_t>(classes[which[n]])];
    for (std::size_t o = 0; o < tc.size(); ++o) {
      ++tc[o].particles;
      if (!oc.evaluated) {
        ++tc[o].not_evaluated;
        continue;
      }
      tc[o].worst_ratio = std::max(tc[o].worst_ratio, oc.worst_ratio[o]);
      if (oc.first_failure[o] < tc[o].first_failure) {
        tc[o].first_failure = oc.first_failure[o];
        tc[o].example = describe(n, o);
      }
    }
  }
}

/// fold() with the examples the outcomes carry.
void fold(const std::vector<Outcome>& outcomes, const std::vector<ParticleClass>& classes, const std::vector<Index>& which,
          std::vector<std::vector<Tally>>& tally) {
  fold(outcomes, classes, which, tally, [&](std::size_t n, std::size_t o) { return outcomes[n].example[o]; });
}

/// The numbers of a particle's first failure for one output, formatted only if fold() keeps it
/// as its class's example (formatting every failing particle's message, four long double
/// snprintf calls each, was about 4 % of the suite's samples in perf).
struct ReproductionFailure {
  std::size_t b = 0;
  int side = 0;
  S estimate = 0, exact = 0, error = 0, allowed = 0;
};

/// The reproduction check proper, for any way of obtaining the estimates: est(i, side_index,
/// own, on_side, e) sets e[b * n_outputs + o] to the scheme's output o at particle i for the field
/// m_b(x - centre) restricted to side s.sides_present[side_index] (and its exact gradient as the
/// prior gradient there), for every b and o; own says whether particle i itself is on that side
/// (the prior gradient is the field's there, zero elsewhere); on_side holds the positions k in
/// s.neighbors.of(i), ascending, of the neighbours on that side (never empty: a side no
/// neighbour is on is skipped); diag[i] the particle's diagnostics (cond, status); mono =
/// monomial_table(s, max_degree).
template <int Dim, typename Estimate>
void reproduction_core(const Setup<Dim>& s, const std::string& scheme_name, const std::vector<MultiIndex<Dim>>& outputs,
                       bool prior_gradient, const Claims<Dim>& claims, int max_degree,
                       const std::vector<std::vector<S>>& mono, const std::vector<Diagnostics<S>>& diag, const Estimate& est,
                       const Tolerance& tol, const Selection& sel, std::vector<CheckResult>& out) {
  const S eps = static_cast<S>(scheme_epsilon(scheme_name));
  const auto basis = taylor_basis<Dim>(max_degree);
  const auto n_particles = s.particles.size();
  const std::size_t n_out = outputs.size();
  std::vector<S> h_power(n_out), h_prior_power(n_out);  // h^|a| and h^(1 - |a|) of output a
  for (std::size_t o = 0; o < n_out; ++o) {
    h_power[o] = std::pow(s.h, degree<Dim>(outputs[o]));
    h_prior_power[o] = std::pow(s.h, 1 - degree<Dim>(outputs[o]));
  }
  std::vector<Outcome> outcomes(n_particles, Outcome(n_out));
  std::vector<ReproductionFailure> failures(n_particles * n_out);
#pragma omp parallel
  {
    std::vector<S> e(basis.size() * n_out);
    std::vector<std::size_t> on_side;
#pragma omp for schedule(dynamic, 16)
    for (long ii = 0; ii < static_cast<long>(n_particles); ++ii) {
      const auto i = static_cast<std::size_t>(ii);
      Outcome& oc = outcomes[i];
      const auto& d = diag[i];
      if (d.status != SolveStatus::ok) continue;
      oc.evaluated = true;
      const auto nb = s.neighbors.of(i);
      const Vec<Dim, S> ri = s.particles.positions[i] - s.centre;
      for (std::size_t si = 0; si < s.sides_present.size(); ++si) {
        const int side = s.sides_present[si];
        on_side.clear();
        for (std::size_t k = 0; k < nb.size(); ++k)
          if (s.particles.sides[nb[k]] == side) on_side.push_back(k);
        if (on_side.empty()) continue;  // the field is zero on the whole stencil: trivially reproduced
        const bool own = s.particles.sides[i] == side;
        est(i, si, own, on_side, e);
        for (std::size_t b = 0; b < basis.size(); ++b) {
          const int p = degree<Dim>(basis[b]);
          // The largest |m_b| on the side, in two interleaved maxima (a shorter dependency chain;
          // a maximum does not depend on the order).
          S big = 0, big_odd = 0;
          const S* mb = mono[b].data();
          std::size_t u = 0;
          for (; u + 1 < on_side.size(); u += 2) {
            big = std::max(big, std::fabs(mb[nb[on_side[u]]]));
            big_odd = std::max(big_odd, std::fabs(mb[nb[on_side[u + 1]]]));
          }
          if (u < on_side.size()) big = std::max(big, std::fabs(mb[nb[on_side[u]]]));
          big = std::max(big, big_odd);
          for (std::size_t o = 0; o < n_out; ++o) {
            if (p >= oc.first_failure[o]) continue;  // already failed at a lower degree
            const S estimate = e[b * n_out + o];
            const S exact = own ? monomial_derivative<Dim>(outputs[o], basis[b], ri) : S(0);
            S scale = big / h_power[o];
            if (own && prior_gradient)  // The prior gradient g_i enters with weights that scale like
              // h^(1 - |a|): its round-off counts too (a particle alone on its side has only that term).
              scale += monomial_gradient<Dim>(basis[b], ri).cwiseAbs().maxCoeff() * h_prior_power[o];
            const S allowed = tolerance(tol, eps, d.cond, exact, scale);
            const S err = std::fabs(estimate - exact);
            if (err <= allowed) {
              if (p <= claims.for_class(o, s.classes[i]))
                oc.worst_ratio[o] = std::max(oc.worst_ratio[o], static_cast<double>(allowed > 0 ? err / allowed : 0));
              continue;
            }
            oc.first_failure[o] = p;
            failures[i * n_out + o] = ReproductionFailure{b, side, estimate, exact, err, allowed};
          }
        }
      }
    }
  }
  std::vector<Index> all(n_particles);
  for (std::size_t i = 0; i < n_particles; ++i) all[i] = static_cast<Index>(i);
  std::vector<std::vector<Tally>> tally(n_particle_classes, std::vector<Tally>(n_out));
  fold(outcomes, s.classes, all, tally, [&](std::size_t i, std::size_t o) {
    const auto& f = failures[i * n_out + o];
    return fmt::format("particle {} (side {}), field {} on side {}: estimate {}, exact {}, error {} > tolerance {}", i,
                       s.particles.sides[i], monomial_label<Dim>(basis[f.b]), f.side, format_significant(f.estimate, 10),
                       format_significant(f.exact, 10), format_significant(f.error, 3), format_significant(f.allowed, 3));
  });
  emit_degree_results<Dim>("reproduction", s, scheme_name, outputs, claims, tally, max_degree, true, sel, out);
}

/// The highest test degree: one above the highest claim (at most 4).
template <int Dim>
int reproduction_degree(const Claims<Dim>& claims) {
  int max_claim = -1;
  for (const int d : claims.degree) max_claim = std::max(max_claim, d);
  return std::min(max_claim + 1, 4);
}

/// Reproduction from effective weights (built-in and plugin schemes).
template <int Dim>
void reproduction(const Setup<Dim>& s, const Scheme<Dim, S>& scheme, const Claims<Dim>& claims, const AllWeights<Dim>& aw,
                  const Tolerance& tol, const Selection& sel, std::vector<CheckResult>& out) {
  const int max_degree = reproduction_degree(claims);
  const auto basis = taylor_basis<Dim>(max_degree);
  const auto mono = monomial_table(s, max_degree);
  const bool prior = scheme.needs_prior_gradient();
  const std::size_t n_out = scheme.outputs().size();
  // e[b][o] = sum over the neighbours k on the side (ascending) of w_ok m_b(x_k), then the prior
  // gradient's terms: the neighbours on the side gathered once, the sums as blocked dot products.
  // (The copies are of the values' bytes: an x87 load and store of a long double costs ten
  // times a 16-byte move.)
  const auto copy = [](S& to, const S& from) { std::memcpy(&to, &from, sizeof(S)); };
  const auto est = [&](std::size_t i, std::size_t, bool own, const std::vector<std::size_t>& on_side, std::vector<S>& e) {
    thread_local std::vector<S> wk, mk;
    const auto nb = s.neighbors.of(i);
    const auto& w = aw.w[i];
    const std::size_t nu = on_side.size();
    // Every neighbour on the side (the usual case): the weights' rows are the operand as they are.
    const bool all = nu == nb.size() && w.n_stencil == nb.size();
    if (!all) wk.resize(n_out * nu);
    mk.resize(basis.size() * nu);
    for (std::size_t u = 0; u < nu; ++u) {
      const std::size_t k = on_side[u];
      if (!all)
        for (std::size_t o = 0; o < n_out; ++o) copy(wk[o * nu + u], w.phi[o * w.n_stencil + k]);
      for (std::size_t b = 0; b < basis.size(); ++b) copy(mk[b * nu + u], mono[b][nb[k]]);
    }
    blocked_product(mk.data(), all ? w.phi.data() : wk.data(), basis.size(), n_out, nu,
                    [&](std::size_t b, std::size_t o, S v) { e[b * n_out + o] = v; });
    if (prior && own)
      for (std::size_t b = 0; b < basis.size(); ++b) {
        const Vec<Dim, S> g = monomial_gradient<Dim>(basis[b], Vec<Dim, S>(s.particles.positions[i] - s.centre));
        for (std::size_t o = 0; o < n_out; ++o)
          for (int a = 0; a < Dim; ++a) e[b * n_out + o] += w.prior[o * Dim + static_cast<std::size_t>(a)] * g[a];
      }
  };
  reproduction_core<Dim>(s, scheme.name(), scheme.outputs(), prior, claims, max_degree, mono, aw.d, est, tol, sel, out);
}

/// The particle set of a case with field f (and its prior gradient f_x, ... when asked for), as an
/// external scheme receives it.
template <int Dim>
ParticleSet<Dim, S> with_field(const Setup<Dim>& s, const std::vector<S>& f, const std::vector<Vec<Dim, S>>* prior) {
  ParticleSet<Dim, S> p = s.particles;
  p.field_names.clear();
  p.fields.clear();
  p.set_field("f") = f;
  if (prior) {
    const auto names = prior_gradient_columns<Dim>("f");
    for (int a = 0; a < Dim; ++a) {
      auto& col = p.set_field(names[static_cast<std::size_t>(a)]);
      for (std::size_t j = 0; j < f.size(); ++j) col[j] = (*prior)[j][a];
    }
  }
  p.sides_given = true;
  return p;
}

template <int Dim>
std::vector<std::string> output_names(const std::vector<MultiIndex<Dim>>& outputs) {
  std::vector<std::string> names;
  for (const auto& a : outputs) names.push_back(derivative_name<Dim>(a));
  return names;
}

/// Reproduction of an external scheme: one subprocess call per test field (monomial and side).
template <int Dim>
void external_reproduction(const Setup<Dim>& s, const Scheme<Dim, S>& scheme, const ExternalSpec& ext, const Claims<Dim>& claims,
                           const Tolerance& tol, const Selection& sel, std::vector<CheckResult>& out) {
  const int max_degree = reproduction_degree(claims);
  const auto basis = taylor_basis<Dim>(max_degree);
  const auto mono = monomial_table(s, max_degree);
  const auto outputs = scheme.outputs();
  const auto names = output_names<Dim>(outputs);
  const std::size_t n = s.particles.size();
  // One call per (side, monomial), run concurrently (the calls are independent processes); the
  // error reported is that of the first failing call in this order, whatever the thread count.
  const std::size_t n_calls = s.sides_present.size() * basis.size();
  std::vector<ExternalValues> calls(n_calls);
  ExceptionCollector errors;
#pragma omp parallel for schedule(dynamic, 1)
  for (long cc = 0; cc < static_cast<long>(n_calls); ++cc)
    errors.run(cc, [&] {
      const auto c = static_cast<std::size_t>(cc);
      const std::size_t si = c / basis.size(), b = c % basis.size();
      const int side = s.sides_present[si];
      std::vector<S> f(n, S(0));
      std::vector<Vec<Dim, S>> g(n, Vec<Dim, S>::Zero());
      for (std::size_t j = 0; j < n; ++j) {
        if (s.particles.sides[j] != side) continue;
        f[j] = mono[b][j];
        g[j] = monomial_gradient<Dim>(basis[b], Vec<Dim, S>(s.particles.positions[j] - s.centre));
      }
      const std::string what =
          fmt::format("case {}, kernel {}, field {} on side {}", s.spec.name, s.kernel.name(), monomial_label<Dim>(basis[b]), side);
      calls[c] = run_external<Dim>(ext, with_field(s, f, ext.needs_prior_gradient ? &g : nullptr), s.kernel.name(), s.h, names, what);
    });
  errors.rethrow();
  std::vector<Diagnostics<S>> diag(n);
  for (const auto& v : calls)
    for (std::size_t i = 0; i < n; ++i) {
      diag[i].cond = std::max(diag[i].cond, v.cond[i]);
      diag[i].status = std::max(diag[i].status, v.status[i]);
    }
  const auto est = [&](std::size_t i, std::size_t si, bool, const std::vector<std::size_t>&, std::vector<S>& e) {
    for (std::size_t b = 0; b < basis.size(); ++b)
      for (std::size_t o = 0; o < outputs.size(); ++o) e[b * outputs.size() + o] = calls[si * basis.size() + b].values[i][o];
  };
  reproduction_core<Dim>(s, scheme.name(), outputs, ext.needs_prior_gradient, claims, max_degree, mono, diag, est, tol, sel, out);
}

// ---------------------------------------------------------------------------------------------
// Same-as: a loaded scheme that claims to equal a built-in gets the built-in's values, to
// round-off, on a smooth non-polynomial field (a consistent but different operator passes the
// reproduction check and fails this one).

/// f(x) = sin(1.3 u_0 + 0.4) + cos(0.9 u_1 - 0.2) + exp(0.5 u_2), u = (x - centre) / L, L the
/// half-extent of the case; and its gradient.
template <int Dim>
void smooth_field(const Setup<Dim>& s, std::vector<S>& f, std::vector<Vec<Dim, S>>& g) {
  S extent = s.h;
  for (const auto& x : s.particles.positions) extent = std::max(extent, (x - s.centre).cwiseAbs().maxCoeff());
  const S L = extent;
  const std::size_t n = s.particles.size();
  f.assign(n, S(0));
  g.assign(n, Vec<Dim, S>::Zero());
  for (std::size_t j = 0; j < n; ++j) {
    const Vec<Dim, S> u = (s.particles.positions[j] - s.centre) / L;
    f[j] += std::sin(S(1.3) * u[0] + S(0.4));
    g[j][0] += S(1.3) / L * std::cos(S(1.3) * u[0] + S(0.4));
    if constexpr (Dim >= 2) {
      f[j] += std::cos(S(0.9) * u[1] - S(0.2));
      g[j][1] -= S(0.9) / L * std::sin(S(0.9) * u[1] - S(0.2));
    }
    if constexpr (Dim >= 3) {
      f[j] += std::exp(S(0.5) * u[2]);
      g[j][2] += S(0.5) / L * std::exp(S(0.5) * u[2]);
    }
  }
}

template <int Dim>
void same_as_check(const Setup<Dim>& s, const Scheme<Dim, S>& scheme, const ExternalSpec* ext, const std::string& builtin_name,
                   const Tolerance& tol, const Selection& sel, std::vector<CheckResult>& out) {
  const auto builtin = make_scheme<Dim, S>(builtin_name);
  const auto user_outputs = scheme.outputs(), ref_outputs = builtin->outputs();
  const auto names = output_names<Dim>(user_outputs);
  std::vector<std::size_t> ref_index;
  for (const auto& a : user_outputs) {
    const auto it = std::find(ref_outputs.begin(), ref_outputs.end(), a);
    if (it == ref_outputs.end())
      throw InputError(fmt::format("scheme '{}' claims to equal '{}', which has no output {} in {}D", scheme.name(), builtin_name,
                                   derivative_name<Dim>(a), Dim));
    ref_index.push_back(static_cast<std::size_t>(it - ref_outputs.begin()));
  }
  std::vector<S> f;
  std::vector<Vec<Dim, S>> g;
  smooth_field(s, f, g);
  const auto aw = all_weights(s, *builtin);
  const std::size_t n = s.particles.size(), n_out = user_outputs.size();
  std::vector<std::vector<S>> user(n, std::vector<S>(n_out));
  std::vector<Diagnostics<S>> user_diag(n);
  if (ext) {
    const auto v = run_external<Dim>(*ext, with_field(s, f, ext->needs_prior_gradient ? &g : nullptr), s.kernel.name(), s.h, names,
                                     fmt::format("case {}, kernel {}, smooth field", s.spec.name, s.kernel.name()));
    for (std::size_t i = 0; i < n; ++i) {
      user[i] = v.values[i];
      user_diag[i].cond = v.cond[i];
      user_diag[i].status = v.status[i];
    }
  } else {
    ExceptionCollector errors;
#pragma omp parallel
    {
      Stencil<Dim, S> st;
#pragma omp for schedule(dynamic, 16)
      for (long ii = 0; ii < static_cast<long>(n); ++ii)
        errors.run(ii, [&] {
          const auto i = static_cast<std::size_t>(ii);
          build_stencil(s.particles, s.neighbors, s.kernel, s.h, static_cast<Index>(i), scheme.kernel_order(), st);
          SchemeInput<Dim, S> in{st, f, std::nullopt};
          if (scheme.needs_prior_gradient()) in.prior_gradient = g[i];
          user_diag[i] = scheme.evaluate(in, user[i]);
        });
    }
    errors.rethrow();
  }
  const S eps = static_cast<S>(scheme_epsilon(scheme.name()));
  struct Unit {
    std::size_t particles = 0, not_evaluated = 0;
    double worst = 0;
    std::string example;
  };
  std::vector<std::vector<Unit>> units(n_particle_classes, std::vector<Unit>(n_out));
  for (std::size_t i = 0; i < n; ++i) {
    const auto nb = s.neighbors.of(i);
    const auto& w = aw.w[i];
    for (std::size_t o = 0; o < n_out; ++o) {
      Unit& u = units[static_cast<std::size_t>(s.classes[i])][o];
      ++u.particles;
      const bool ref_ok = aw.d[i].status == SolveStatus::ok, user_ok = user_diag[i].status == SolveStatus::ok;
      if (ref_ok != user_ok) {
        if (u.example.empty())
          u.example = fmt::format("particle {}: status {} from {}, {} from {}", i, to_string(user_diag[i].status), scheme.name(),
                                  to_string(aw.d[i].status), builtin_name);
        u.worst = std::numeric_limits<double>::infinity();
        continue;
      }
      if (!ref_ok) {
        ++u.not_evaluated;
        continue;
      }
      const std::size_t c = ref_index[o];
      // scale as for stored references: (sum_j |phi_j|) max_j |f_j| (+ |prior weight . prior|)
      S ref = 0, sum_w = 0, max_f = 0;
      for (std::size_t k = 0; k < nb.size(); ++k) {
        ref += w.at(c, k) * f[nb[k]];
        sum_w += std::fabs(w.at(c, k));
        max_f = std::max(max_f, std::fabs(f[nb[k]]));
      }
      S scale = sum_w * max_f;
      if (builtin->needs_prior_gradient())
        for (int a = 0; a < Dim; ++a) {
          ref += w.prior[c * Dim + static_cast<std::size_t>(a)] * g[i][a];
          scale += std::fabs(w.prior[c * Dim + static_cast<std::size_t>(a)] * g[i][a]);
        }
      const S cond = std::max(aw.d[i].cond, user_diag[i].cond);
      const S allowed = tolerance(tol, eps, cond, ref, scale);
      const S err = std::fabs(user[i][o] - ref);
      const double ratio = allowed > 0 ? static_cast<double>(err / allowed) : (err > 0 ? std::numeric_limits<double>::infinity() : 0);
      if (ratio > 1 && u.example.empty())
        u.example = fmt::format("particle {}: {} {} = {}, {} {}, difference {} > tolerance {}", i, scheme.name(), names[o],
                                format_significant(user[i][o], 12), builtin_name, format_significant(ref, 12),
                                format_significant(err, 3), format_significant(allowed, 3));
      u.worst = std::max(u.worst, ratio);
    }
  }
  for (const auto cls : s.spec.classes)
    for (std::size_t o = 0; o < n_out; ++o) {
      const Unit& u = units[static_cast<std::size_t>(cls)][o];
      if (u.particles == 0) continue;
      CheckResult r;
      r.type = "same-as";
      r.case_name = s.spec.name;
      r.kernel = s.kernel.name();
      r.scheme = scheme.name();
      r.particle_class = to_string(cls);
      r.derivative = names[o];
      r.dimension = Dim;
      r.id = unit_id("same-as", s.spec, r.kernel, r.scheme) + "/" + r.particle_class + "/" + r.derivative;
      if (!sel.result(r.id)) continue;
      r.n_particles = u.particles;
      r.n_not_evaluated = u.not_evaluated;
      r.worst_ratio = u.worst;
      if (u.worst > 1) {
        r.status = CheckStatus::fail;
        r.message = fmt::format("{} {}D {} {}: differs from {} (which it claims to equal): {}", scheme.name(), Dim, r.particle_class,
                                names[o], builtin_name, u.example);
      } else {
        r.message = fmt::format("equals {} to {:.3g} of the round-off tolerance", builtin_name, u.worst);
      }
      out.push_back(r);
    }
}

// ---------------------------------------------------------------------------------------------
// Moment conditions from weights probed through evaluate() (the black-box view).

/// Probes the scheme at particle i through evaluate() (unit field at each stencil entry, unit
/// prior gradients) and checks the moment conditions of the probed weights.
template <int Dim>
Outcome moment_outcome(const Setup<Dim>& s, const Scheme<Dim, S>& scheme, const Claims<Dim>& claims, const Tolerance& tol,
                       const std::vector<MultiIndex<Dim>>& basis, Index i) {
  const auto outputs = scheme.outputs();
  const S eps = static_cast<S>(scheme_epsilon(scheme.name()));
  Outcome oc(outputs.size());
  Stencil<Dim, S> st;
  build_stencil(s.particles, s.neighbors, s.kernel, s.h, i, scheme.kernel_order(), st);
  const S cond_max = default_cond_max<S>();
  const std::size_t m = st.size();
  std::vector<std::vector<S>> phi(outputs.size(), std::vector<S>(m));
  std::vector<std::vector<S>> prior(outputs.size(), std::vector<S>(Dim, S(0)));
  std::vector<S> conds(m);
  bool ok = true;
  // The probes (field k: 1 at stencil entry k, 0 elsewhere; zero prior gradient) in one
  // evaluate_fields() call per thread, on contiguous ranges of k: a built-in scheme builds its
  // systems once per range instead of once per probe (the same bits; the default suite's 3D
  // moment checks took ~2 s of its ~5.5 s on a Zen 4 machine, docs/performance.md).
  const std::size_t n_out = outputs.size();
  ExceptionCollector errors;
#pragma omp parallel
  {
    const auto n_threads = static_cast<std::size_t>(omp_get_num_threads());
    const auto thread = static_cast<std::size_t>(omp_get_thread_num());
    const std::size_t begin = m * thread / n_threads, end = m * (thread + 1) / n_threads, n_probes = end - begin;
    errors.run(static_cast<long>(begin), [&] {
      if (n_probes == 0) return;
      std::vector<S> values(n_probes * m, S(0)), got(n_probes * n_out);
      for (std::size_t f = 0; f < n_probes; ++f) values[f * m + begin + f] = 1;
      const std::vector<Vec<Dim, S>> priors(n_probes, Vec<Dim, S>::Zero());
      std::vector<Diagnostics<S>> diag(n_probes);
      scheme.evaluate_fields(st, n_probes, values, priors, got, diag);
      for (std::size_t f = 0; f < n_probes; ++f) {
        const std::size_t k = begin + f;
        const auto& d = diag[f];
        if (classify(d.status == SolveStatus::singular, d.cond, cond_max) != SolveStatus::ok || d.status != SolveStatus::ok) {
#pragma omp atomic write
          ok = false;
        }
        conds[k] = d.cond;
        for (std::size_t o = 0; o < n_out; ++o) phi[o][k] = got[f * n_out + o];
      }
    });
  }
  errors.rethrow();
  if (!ok) return oc;
  oc.evaluated = true;
  const S cond = *std::max_element(conds.begin(), conds.end());
  if (scheme.needs_prior_gradient()) {
    // Dim probes: field 0, prior gradient e_a.
    const std::vector<S> values(static_cast<std::size_t>(Dim) * m, S(0));
    std::vector<Vec<Dim, S>> priors(Dim, Vec<Dim, S>::Zero());
    for (int a = 0; a < Dim; ++a) priors[static_cast<std::size_t>(a)][a] = 1;
    std::vector<S> got(static_cast<std::size_t>(Dim) * n_out);
    std::vector<Diagnostics<S>> diag(Dim);
    scheme.evaluate_fields(st, Dim, values, priors, got, diag);
    for (int a = 0; a < Dim; ++a)
      for (std::size_t o = 0; o < n_out; ++o) prior[o][static_cast<std::size_t>(a)] = got[static_cast<std::size_t>(a) * n_out + o];
  }
  // sum_k phi_k^a m_b(r_k) (+ prior . grad m_b(0)) = delta_ab: per side for piecewise schemes,
  // over the whole stencil otherwise.
  constexpr int everywhere = std::numeric_limits<int>::min();
  std::vector<int> sides;
  if (claims.piecewise) {
    for (std::size_t k = 0; k < m; ++k) {
      const int sd = s.particles.sides[st.j[k]];
      if (std::find(sides.begin(), sides.end(), sd) == sides.end()) sides.push_back(sd);
    }
  } else {
    sides.push_back(everywhere);
  }
  std::vector<std::vector<S>> monomials(basis.size(), std::vector<S>(m));  // m_b(r_k), once for every side
  for (std::size_t b = 0; b < basis.size(); ++b)
    for (std::size_t k = 0; k < m; ++k) monomials[b][k] = taylor_monomial<Dim, S>(basis[b], Vec<Dim, S>(st.rho[k] * st.h));
  for (const int side : sides) {
    const bool own = side == everywhere || side == st.side_i;
    for (std::size_t b = 0; b < basis.size(); ++b) {
      const int p = degree<Dim>(basis[b]);
      const std::vector<S>& mono_b = monomials[b];
      for (std::size_t o = 0; o < outputs.size(); ++o) {
        if (p >= oc.first_failure[o]) continue;
        // Round-off scale: every weight carries an error of order cond eps max_k |phi_k|, so the
        // sum's error is bounded by cond eps (sum_k |phi_k|) max_k |m_b(r_k)|.
        S sum = 0, weight_sum = 0, biggest = 0;
        for (std::size_t k = 0; k < m; ++k) {
          if (side != everywhere && s.particles.sides[st.j[k]] != side) continue;
          const S mono = mono_b[k];
          sum += phi[o][k] * mono;
          weight_sum += std::fabs(phi[o][k]);
          biggest = std::max(biggest, std::fabs(mono));
        }
        S mag = weight_sum * biggest;
        if (own && p == 1) {
          int axis = 0;
          while (basis[b][static_cast<std::size_t>(axis)] == 0) ++axis;
          sum += prior[o][static_cast<std::size_t>(axis)];
          // The prior weights of an output come out of one solve together (B^-1 times a sum), so
          // each carries an error of order cond eps times the largest of them, also the ones
          // that are exactly zero in exact arithmetic (found by mfverify random: a particle
          // alone on its side, where the prior weights are B^-1 B = I up to round-off).
          S row = 0;
          for (int a = 0; a < Dim; ++a) row = std::max(row, std::fabs(prior[o][static_cast<std::size_t>(a)]));
          mag += row;
        }
        const S expected = own && basis[b] == outputs[o] ? S(1) : S(0);
        const S allowed = tolerance(tol, eps, cond, expected, mag);
        const S err = std::fabs(sum - expected);
        if (err <= allowed) {
          if (p <= claims.degree[o]) oc.worst_ratio[o] = std::max(oc.worst_ratio[o], static_cast<double>(allowed > 0 ? err / allowed : 0));
          continue;
        }
        oc.first_failure[o] = p;
        oc.example[o] = fmt::format("particle {}: sum_j phi_j^{} m_{}(r_ij){} = {}, expected {} (tolerance {})", i,
                                    derivative_name<Dim>(outputs[o]), derivative_name<Dim>(basis[b]),
                                    side == everywhere ? "" : " over side " + std::to_string(side), format_significant(sum, 10),
                                    format_significant(expected, 3), format_significant(allowed, 3));
      }
    }
  }
  return oc;
}

template <int Dim>
void moments(const Setup<Dim>& s, const Scheme<Dim, S>& scheme, const Claims<Dim>& claims, int sample, const Tolerance& tol,
             const Selection& sel, std::vector<CheckResult>& out) {
  const auto outputs = scheme.outputs();
  int max_claim = -1;
  for (const int d : claims.degree) max_claim = std::max(max_claim, d);
  const auto basis = taylor_basis<Dim>(std::min(max_claim + 1, 4));
  std::vector<std::vector<Tally>> tally(n_particle_classes, std::vector<Tally>(outputs.size()));
  // Per class: the evenly spaced sample first, then the other members, until `sample` particles
  // could be evaluated (a corner particle may be singular for a high order where its neighbour
  // is not); a class none of whose particles can be evaluated is reported as such.
  for (const auto cls : s.spec.classes) {
    std::vector<Index> members;
    for (std::size_t i = 0; i < s.classes.size(); ++i)
      if (s.classes[i] == cls) members.push_back(static_cast<Index>(i));
    if (members.empty()) continue;
    std::vector<Index> order = sample_particles_of(members, static_cast<std::size_t>(sample));
    for (const Index i : members)
      if (std::find(order.begin(), order.end(), i) == order.end()) order.push_back(i);
    std::vector<Outcome> got;
    std::vector<Index> which;
    int evaluated = 0;
    for (const Index i : order) {
      got.push_back(moment_outcome<Dim>(s, scheme, claims, tol, basis, i));
      which.push_back(i);
      if (got.back().evaluated && ++evaluated == sample) break;
    }
    if (evaluated > 0) {  // only evaluated particles count: the others were skipped, not tested
      std::vector<Outcome> kept;
      std::vector<Index> kept_which;
      for (std::size_t n = 0; n < got.size(); ++n)
        if (got[n].evaluated) {
          kept.push_back(got[n]);
          kept_which.push_back(which[n]);
        }
      fold(kept, s.classes, kept_which, tally);
    } else {
      fold(got, s.classes, which, tally);
    }
  }
  emit_degree_results<Dim>("moments", s, scheme.name(), outputs, claims, tally, static_cast<int>(std::min(max_claim + 1, 4)), false, sel, out);
}

// ---------------------------------------------------------------------------------------------
// Reference values.

/// Computes the reference entries of one (case, kernel, scheme).
template <int Dim>
std::vector<ReferenceEntry> reference_entries(const Setup<Dim>& s, const Scheme<Dim, S>& scheme, const CheckSpec& check,
                                              const Tolerance& tol) {
  auto particles = s.particles;
  sample_field(particles, "f", reference_field<Dim>(*check.field), true);
  const auto outputs = scheme.outputs();
  const S eps = static_cast<S>(scheme_epsilon(scheme.name()));
  EvaluationRequest req;
  req.targets = sample_particles(s, check.sample);
  for (const long p : check.particles) {
    if (p >= static_cast<long>(particles.size()))
      throw InputError("case '" + s.spec.name + "': reference particle " + std::to_string(p) + " does not exist (" +
                       std::to_string(particles.size()) + " particles)");
    if (std::find(req.targets.begin(), req.targets.end(), static_cast<Index>(p)) == req.targets.end())
      req.targets.push_back(static_cast<Index>(p));
  }
  std::sort(req.targets.begin(), req.targets.end());
  const auto ev = evaluate(scheme, particles, s.neighbors, s.kernel, s.h, req, default_cond_max<S>());
  std::vector<ReferenceEntry> out;
  Stencil<Dim, S> st;
  Weights<Dim, S> w;
  const auto& f = particles.field("f");
  const auto prior_names = prior_gradient_columns<Dim>("f");
  for (std::size_t t = 0; t < ev.targets.size(); ++t) {
    const Index i = ev.targets[t];
    build_stencil(particles, s.neighbors, s.kernel, s.h, i, scheme.kernel_order(), st);
    scheme.weights(st, w);
    for (std::size_t o = 0; o < outputs.size(); ++o) {
      ReferenceEntry e;
      e.id = unit_id("reference", s.spec, s.kernel.name(), scheme.name()) + "/particle-" + std::to_string(i) + "/" +
             derivative_name<Dim>(outputs[o]);
      e.case_name = s.spec.name;
      e.kernel = s.kernel.name();
      e.scheme = scheme.name();
      e.output = derivative_name<Dim>(outputs[o]);
      e.particle = static_cast<long>(i);
      e.h = s.h;
      e.status = to_string(ev.diagnostics[t].status);
      e.cond = ev.diagnostics[t].cond;
      e.value = ev.value(t, o);
      if (ev.diagnostics[t].status == SolveStatus::ok) {
        // Round-off scale (sum_k |phi_k|) max_k |f_k| (+ the prior terms): see docs/tolerances.md.
        S weight_sum = 0, biggest = 0, mag = 0;
        for (std::size_t k = 0; k < st.size(); ++k) {
          weight_sum += std::fabs(w.at(o, k));
          biggest = std::max(biggest, std::fabs(f[st.j[k]]));
        }
        mag = weight_sum * biggest;
        for (int a = 0; a < Dim; ++a)
          mag += std::fabs(w.prior[o * Dim + static_cast<std::size_t>(a)] * particles.field(prior_names[static_cast<std::size_t>(a)])[i]);
        e.tolerance = tolerance(tol, eps, e.cond, e.value, mag);
      }
      out.push_back(e);
    }
  }
  return out;
}

CheckResult error_result(const std::string& id, const std::string& type, const std::string& message) {
  CheckResult r;
  r.id = id;
  r.type = type;
  r.status = CheckStatus::error;
  r.message = message;
  return r;
}

// ---------------------------------------------------------------------------------------------
// Error decomposition: smoothing and discretisation errors at sampled particles.

template <int Dim>
void decomposition_check(const Setup<Dim>& s, const Scheme<Dim, S>& scheme, const Claims<Dim>& claims, const CheckSpec& check,
                         const Selection& sel, std::vector<CheckResult>& out) {
  const std::string uid = unit_id("decomposition", s.spec, s.kernel.name(), scheme.name());
  if (s.spec.generator != "lattice") {
    out.push_back(error_result(uid, "decomposition", "a decomposition needs a lattice case (its cells are the domain)"));
    return;
  }
  // The lattice's cells: [-dx/2, (n - 1) dx + dx/2] per axis (graded: the first and last cells).
  const auto [lo, hi] = cell_box<Dim>(s.particles);
  const auto targets = sample_particles(s, check.sample);
  int degree_of_field = -1;
  {
    const auto p = reference_field<Dim>(*check.field);
    degree_of_field = p.degree();
  }
  std::unique_ptr<geometry::Interface<Dim>> iface = s.spec.interface ? make_interface<Dim>(*s.spec.interface) : nullptr;
  const auto rows = decompose<Dim>(s.particles, scheme.name(), s.kernel.name(), s.h, lo, hi, iface.get(), *check.field, targets,
                                   {1e-11, 1e-12});
  const auto outputs = scheme.outputs();
  std::map<std::string, CheckResult> by_class;
  std::map<std::string, std::set<Index>> particles_of;
  for (const auto& r : rows) particles_of[to_string(r.particle_class)].insert(r.particle);
  for (const auto& r : rows) {
    const std::string cls = to_string(r.particle_class);
    auto& c = by_class[cls];
    if (c.id.empty()) {
      c.type = "decomposition";
      c.case_name = s.spec.name;
      c.kernel = s.kernel.name();
      c.scheme = scheme.name();
      c.particle_class = cls;
      c.dimension = Dim;
      c.id = uid + "/" + cls;
      c.n_particles = particles_of[cls].size();
    }
    if (r.status != "ok") {
      if (r.status.rfind("quadrature", 0) == 0 || r.status.rfind("continuous", 0) == 0) {
        c.status = CheckStatus::error;
        if (c.message.empty()) c.message = fmt::format("particle {}: {}", r.particle, r.status);
      } else {
        ++c.n_not_evaluated;
      }
      continue;
    }
    std::size_t o = 0;
    while (o < outputs.size() && derivative_name<Dim>(outputs[o]) != r.output) ++o;
    const double scale = std::pow(static_cast<double>(s.h), degree<Dim>(outputs[o]));
    c.worst_ratio = std::max(c.worst_ratio, std::fabs(r.total) * scale);
    // Where the claim covers the field, both errors must vanish: the continuous form to the
    // quadrature's tolerance, the discrete one to round-off (1e-8 on h^|a| D^a f covers both).
    if (degree_of_field <= claims.for_class(o, r.particle_class)) {
      const double allowed = 1e-8 * (1 + std::fabs(static_cast<double>(r.exact)) * scale);
      if ((std::fabs(r.smoothing) * scale > allowed || std::fabs(r.discretisation) * scale > allowed) && c.status == CheckStatus::pass) {
        c.status = CheckStatus::fail;
        c.message = fmt::format("particle {} {}: the scheme claims degree {} but the smoothing error is {} and the "
                                "discretisation error {}", r.particle, r.output, claims.for_class(o, r.particle_class),
                                format_significant(r.smoothing, 3), format_significant(r.discretisation, 3));
      }
    }
  }
  // Report the largest errors per class in the message of passing checks.
  for (auto& [cls, c] : by_class) {
    double sm = 0, di = 0;
    for (const auto& r : rows)
      if (to_string(r.particle_class) == cls && r.status == "ok") {
        sm = std::max(sm, std::fabs(r.smoothing));
        di = std::max(di, std::fabs(r.discretisation));
      }
    if (c.status == CheckStatus::pass)
      c.message = fmt::format("max |smoothing| {}, max |discretisation| {} over {} particles", format_significant(sm, 3),
                              format_significant(di, 3), c.n_particles);
    if (sel.result(c.id)) out.push_back(c);
  }
}

// ---------------------------------------------------------------------------------------------
// Driver.

struct Context {
  const Suite& suite;
  const Selection& sel;
  RunResult& result;
  /// Reference entries computed, per reference file.
  std::map<std::string, std::vector<ReferenceEntry>> computed_refs;
  /// Per canary: the cases it ran on, and the failures the reproduction check found.
  std::map<std::string, int> canary_runs;
  std::map<std::string, std::vector<std::string>> canary_failures;
  std::map<std::string, int> dimension_of_case;
};

const SchemeSpec* find_scheme_spec(const Suite& suite, const std::string& name) {
  for (const auto& s : suite.schemes)
    if (s.name == name) return &s;
  return nullptr;
}


template <int Dim>
void run_case(const CaseSpec& spec, Context& ctx) {
  const auto interface = spec.interface ? make_interface<Dim>(*spec.interface) : nullptr;
  const auto particles = case_particles<Dim>(spec, interface.get());
  for (const auto& kernel_name : spec.kernels) {
    std::optional<Setup<Dim>> setup;
    for (const auto& check : ctx.suite.checks) {
      if (check.type == "published" || check.type == "kernels" || check.type == "convergence") continue;
      if (!any_glob(check.cases, spec.name) || !any_glob(check.kernels, kernel_name)) continue;
      std::vector<std::string> names;
      if (check.type == "canary") names.push_back(check.canary);
      else
        for (const auto& sc : ctx.suite.schemes)
          if (any_glob(check.schemes, sc.name)) names.push_back(sc.name);
      for (const auto& name : names) {
        const std::string type = check.type == "canary" ? "canary" : check.type;
        const SchemeSpec* sspec = find_scheme_spec(ctx.suite, name);
        // A loaded scheme that claims to equal a built-in gets a same-as check with its reproduction check.
        const std::string same = sspec && sspec->added && type == "reproduction" ? same_as_of(name) : std::string();
        const bool same_selected = !same.empty() && ctx.sel.unit({"same-as", spec.name, kernel_name, name});
        const bool selected = ctx.sel.unit({type == "canary" ? "reproduction" : type, spec.name, kernel_name, name}) ||
                              (type == "canary" && ctx.sel.unit({"canary", name}));
        if (!selected && !same_selected) continue;
        if (sspec && sspec->added && check.type != "reproduction" && check.type != "moments") continue;
        const auto scheme = scheme_by_name<Dim>(name);
        if (!scheme) continue;  // a plugin scheme without this dimension
        const auto kernel = Kernel::from_name(kernel_name);
        if (scheme->kernel_order() > kernel.smoothness()) continue;  // not applicable (refused)
        if (!setup) setup.emplace(make_setup<Dim>(spec, particles, kernel_name, interface.get()));
        const Claims<Dim> claims = claims_of<Dim>(*scheme, find_scheme_spec(ctx.suite, name));
        const ExternalSpec* ext = find_external(name);
        if (ext && !setup->blocked.empty()) continue;  // visibility-filtered neighbours: not expressible in the protocol
        if (same_selected)
          same_as_check(*setup, *scheme, ext, same, ctx.suite.tolerances.same_as, ctx.sel, ctx.result.checks);
        if (!selected) continue;
        if (ext) {  // external schemes run per case and field: reproduction only (docs/external.md)
          if (check.type == "reproduction")
            external_reproduction(*setup, *scheme, *ext, claims, ctx.suite.tolerances.reproduction, ctx.sel, ctx.result.checks);
        } else if (check.type == "reproduction" || check.type == "canary") {
          const auto aw = all_weights(*setup, *scheme);
          if (check.type == "reproduction") {
            reproduction(*setup, *scheme, claims, aw, ctx.suite.tolerances.reproduction, ctx.sel, ctx.result.checks);
          } else {
            std::vector<CheckResult> caught;
            const RunOptions all;
            const Selection everything{all};
            reproduction(*setup, *scheme, claims, aw, ctx.suite.tolerances.reproduction, everything, caught);
            ++ctx.canary_runs[name];
            for (const auto& r : caught)
              if (r.status == CheckStatus::fail) ctx.canary_failures[name].push_back(r.message);
          }
        } else if (check.type == "moments") {
          moments(*setup, *scheme, claims, check.sample, ctx.suite.tolerances.moments, ctx.sel, ctx.result.checks);
        } else if (check.type == "decomposition") {
          decomposition_check(*setup, *scheme, claims, check, ctx.sel, ctx.result.checks);
        } else if (check.type == "reference") {
          const std::string uid = unit_id("reference", spec, kernel_name, name);
          if (!ctx.sel.result(uid)) continue;
          auto entries = reference_entries(*setup, *scheme, check, ctx.suite.tolerances.reference);
          auto& bucket = ctx.computed_refs[check.file];
          bucket.insert(bucket.end(), entries.begin(), entries.end());
        }
      }
    }
  }
}

void run_cases(Context& ctx) {
  for (const auto& spec : ctx.suite.cases) {
    try {
      const int dim = case_dimension(spec);
      ctx.dimension_of_case[spec.name] = dim;
      switch (dim) {
        case 1: run_case<1>(spec, ctx); break;
        case 2: run_case<2>(spec, ctx); break;
        default: run_case<3>(spec, ctx); break;
      }
    } catch (const std::exception& e) {
      ctx.result.checks.push_back(error_result("case/" + spec.name, "case", e.what()));
    }
  }
}

struct ReferenceCheckFile {
  std::string file;
};

/// The distinct reference files of a suite, in the order of their first check.
std::vector<std::string> reference_files(const Suite& suite) {
  std::vector<std::string> files;
  for (const auto& check : suite.checks)
    if (check.type == "reference" && std::find(files.begin(), files.end(), check.file) == files.end())
      files.push_back(check.file);
  return files;
}

void compare_references(Context& ctx) {
  for (const auto& file : reference_files(ctx.suite)) {
    const ReferenceCheckFile check{file};
    const auto it = ctx.computed_refs.find(check.file);
    if (it == ctx.computed_refs.end()) continue;
    ReferenceFile stored;
    try {
      stored = read_reference_file(check.file);
    } catch (const InputError& e) {
      ctx.result.checks.push_back(error_result("reference/" + std::filesystem::path(check.file).stem().string(), "reference",
                                               std::string(e.what()) + " (write it with: mfverify bless)"));
      continue;
    }
    std::map<std::string, const ReferenceEntry*> by_id;
    for (const auto& e : stored.entries) by_id[e.id] = &e;
    const S eps_ratio = std::max(S(1), std::numeric_limits<S>::epsilon() / stored.epsilon);
    // One check per (case, kernel, scheme) unit.
    std::map<std::string, CheckResult> units;
    for (const auto& e : it->second) {
      const std::string uid = e.id.substr(0, e.id.find("/particle-"));
      auto& r = units[uid];
      if (r.id.empty()) {
        r.id = uid;
        r.type = "reference";
      }
      ++r.n_particles;
      const auto found = by_id.find(e.id);
      if (found == by_id.end()) {
        r.status = CheckStatus::error;
        if (r.message.empty()) r.message = "no stored reference for " + e.id + " in " + check.file + " (run mfverify bless)";
        continue;
      }
      const ReferenceEntry& ref = *found->second;
      if (ref.status != e.status) {
        r.status = CheckStatus::fail;
        if (r.message.empty()) r.message = e.id + ": stored status " + ref.status + ", computed " + e.status;
        continue;
      }
      if (e.status != "ok") continue;
      const S allowed = ref.tolerance * eps_ratio;
      const S diff = std::fabs(e.value - ref.value);
      r.worst_ratio = std::max(r.worst_ratio, static_cast<double>(allowed > 0 ? diff / allowed : (diff > 0 ? 1e300 : 0)));
      if (diff > allowed) {
        if (r.status == CheckStatus::pass) r.status = CheckStatus::fail;
        if (r.message.empty())
          r.message = fmt::format("{}: stored {}, computed {}, difference {}, tolerance {}", e.id, format_roundtrip(ref.value),
                                  format_roundtrip(e.value), format_significant(diff, 3), format_significant(allowed, 3));
      }
    }
    // Stored entries the suite no longer computes.
    std::set<std::string> computed_ids;
    for (const auto& e : it->second) computed_ids.insert(e.id);
    for (const auto& e : stored.entries) {
      const std::string uid = e.id.substr(0, e.id.find("/particle-"));
      if (computed_ids.count(e.id) || !ctx.sel.result(uid)) continue;
      auto& r = units[uid];
      if (r.id.empty()) {
        r.id = uid;
        r.type = "reference";
      }
      // The unit ran but no longer produces this value (a lost output): a failure, not bad input.
      if (r.status == CheckStatus::pass) r.status = CheckStatus::fail;
      if (r.message.empty()) r.message = "stored reference " + e.id + " is no longer computed (a changed scheme or suite; if intended, run mfverify bless)";
    }
    for (auto& [uid, r] : units) {
      const auto parts = split_path(uid);  // reference/<case>/<kernel>/<scheme>
      if (parts.size() == 4) {
        r.dimension = ctx.dimension_of_case[parts[1]];
        r.case_name = parts[1];
        r.kernel = parts[2];
        r.scheme = parts[3];
      }
      ctx.result.checks.push_back(r);
    }
  }
}

void run_published(Context& ctx) {
  for (const auto& check : ctx.suite.checks) {
    if (check.type != "published") continue;
    const std::string stem = std::filesystem::path(check.file).stem().string();
    if (!ctx.sel.unit({"published", stem})) continue;
    try {
      for (const auto& c : reproduce_seed_tables(load_published(check.file))) {
        const auto& p = c.published;
        CheckResult r;
        r.type = "published";
        r.id = fmt::format("published/{}/table{}/{}/{}/{}", stem, p.table, p.row, p.quantity, p.column);
        if (!ctx.sel.result(r.id)) continue;
        r.scheme = p.column;
        r.status = c.match ? CheckStatus::pass : CheckStatus::fail;
        r.worst_ratio = static_cast<double>(std::fabs(c.computed - p.value) / half_unit(p));
        r.message = fmt::format("printed {}, computed {}{}", p.text, format_roundtrip(c.computed),
                                c.tie ? " (an exact rounding tie)" : "");
        ctx.result.checks.push_back(r);
      }
    } catch (const InputError& e) {
      ctx.result.checks.push_back(error_result("published/" + stem, "published", e.what()));
    }
  }
}

void run_kernel_checks(Context& ctx) {
  for (const auto& check : ctx.suite.checks) {
    if (check.type != "kernels" || !ctx.sel.unit({"kernels"})) continue;
    for (auto& r : kernel_checks(check.kernels))
      if (ctx.sel.result(r.id)) ctx.result.checks.push_back(std::move(r));
  }
}

/// Convergence checks: one refinement study per (case, kernel, scheme) they select, one result
/// per (class, output) of each study.
void run_convergence(Context& ctx) {
  std::vector<StudySpec> studies;
  try {
    studies = convergence_studies(ctx.suite);
  } catch (const InputError& e) {
    ctx.result.checks.push_back(error_result("convergence", "convergence", e.what()));
    return;
  }
  std::size_t index = 0;
  for (const auto& spec : studies) {
    ++index;
    if (!ctx.sel.unit({"convergence", spec.base.name, spec.kernel, spec.scheme})) continue;
    const std::string uid = "convergence/" + spec.base.name + "/" + spec.kernel + "/" + spec.scheme;
    try {
      if (ctx.sel.options.progress)
        std::fprintf(stderr, "study %zu/%zu: %s %s on %s (%dD, %d levels)\n", index, studies.size(), spec.scheme.c_str(),
                     spec.kernel.c_str(), spec.base.name.c_str(), spec.base.dimension, spec.levels);
      const auto r = run_study(spec, ctx.sel.options.progress ? progress_bar() : Progress{});
      for (auto& c : convergence_checks(r))
        if (ctx.sel.result(c.id)) ctx.result.checks.push_back(std::move(c));
    } catch (const InputError& e) {
      ctx.result.checks.push_back(error_result(uid, "convergence", e.what()));
    }
  }
}

void finish_canaries(Context& ctx) {
  for (const auto& check : ctx.suite.checks) {
    if (check.type != "canary") continue;
    CheckResult r;
    r.type = "canary";
    r.scheme = check.canary;
    r.id = "canary/" + check.canary;
    if (!ctx.sel.result(r.id)) continue;
    const int runs = ctx.canary_runs[check.canary];
    const auto& caught = ctx.canary_failures[check.canary];
    if (runs == 0) {
      r.status = CheckStatus::error;
      r.message = "the canary ran on no case (check its cases and kernels)";
    } else if (caught.empty()) {
      r.status = CheckStatus::fail;
      r.message = "the broken scheme " + check.canary + " was NOT caught by the reproduction check";
    } else {
      r.message = fmt::format("caught ({} failing checks), e.g. {}", caught.size(), caught.front());
    }
    ctx.result.checks.push_back(r);
  }
}

}  // namespace

RunResult run_suite(const Suite& suite, const RunOptions& options) {
  const auto t0 = std::chrono::steady_clock::now();
  RunResult result;
  result.suite_name = suite.name;
  result.suite_path = suite.path;
  result.tolerance_source = suite.tolerances.source;
  for (const auto& c : suite.cases)
    if (c.perturbation > 0) result.seeds.push_back({c.name, c.seed, c.perturbation});
  const Selection sel{options};
  Context ctx{suite, sel, result, {}, {}, {}, {}};
  run_cases(ctx);
  compare_references(ctx);
  run_published(ctx);
  run_kernel_checks(ctx);
  run_convergence(ctx);
  finish_canaries(ctx);
  result.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return result;
}

std::string bless_references(const Suite& suite, const RunOptions& options, bool dry_run) {
  RunResult result;
  const Selection sel{options};
  Context ctx{suite, sel, result, {}, {}, {}, {}};
  run_cases(ctx);
  std::string report;
  for (const auto& r : result.checks)
    if (r.status == CheckStatus::error) throw InputError(r.id + ": " + r.message);
  for (const auto& file : reference_files(suite)) {
    const ReferenceCheckFile check{file};
    const auto it = ctx.computed_refs.find(check.file);
    if (it == ctx.computed_refs.end()) continue;
    ReferenceFile fresh = make_reference_file(it->second, suite);
    std::optional<ReferenceFile> old;
    std::error_code ec;
    if (std::filesystem::exists(check.file, ec)) {
      try {
        old = read_reference_file(check.file);
      } catch (const InputError& e) {
        report += std::string("previous file unreadable (") + e.what() + "), replacing it\n";
      }
    }
    // Keep entries of units not selected this time.
    if (old && (!options.filters.empty() || !options.only.empty())) {
      std::set<std::string> ids;
      for (const auto& e : fresh.entries) ids.insert(e.id);
      for (const auto& e : old->entries)
        if (!ids.count(e.id) && !sel.result(e.id.substr(0, e.id.find("/particle-")))) fresh.entries.push_back(e);
      std::sort(fresh.entries.begin(), fresh.entries.end(), [](const auto& a, const auto& b) { return a.id < b.id; });
    }
    const std::string diff = diff_reference_files(old, fresh, check.file);
    report += diff;
    const bool unchanged = old && diff.find(" 0 added, 0 removed, 0 changed") != std::string::npos;
    if (unchanged) report += "  (no value changed: file left as it is)\n";
    else if (!dry_run) write_reference_file(check.file, fresh);
  }
  return report;
}

}  // namespace mfv::verify
