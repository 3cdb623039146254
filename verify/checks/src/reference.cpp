#include "mfv/verify/checks/reference.hpp"

#include "common.hpp"

#include "mfv/core/error.hpp"
#include "mfv/core/format.hpp"
#include "mfv/schemes/stencil.hpp"
#include "mfv/verify/schemes/external.hpp"
#include "mfv/verify/schemes/registry.hpp"
#include "mfv/verify/studies/decomposition.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <limits>
#include <set>

namespace mfv::verify {

using namespace detail;

namespace {

/// The particles whose values a reference check stores: `sample` per class and the listed ones,
/// ascending. InputError for a listed particle that does not exist.
template <int Dim>
std::vector<Index> reference_targets(const Setup<Dim>& s, const ReferenceCheck& check) {
  auto targets = sample_particles(s, check.sample);
  for (const long p : check.particles) {
    if (p >= static_cast<long>(s.n_originals))
      throw InputError("case '" + s.spec.name + "': reference particle " + std::to_string(p) + " does not exist (" +
                       std::to_string(s.n_originals) + " particles)");
    if (s.particles.is_wall(static_cast<std::size_t>(p)))
      throw InputError("case '" + s.spec.name + "': reference particle " + std::to_string(p) + " is a wall particle (never evaluated)");
    if (std::find(targets.begin(), targets.end(), static_cast<Index>(p)) == targets.end()) targets.push_back(static_cast<Index>(p));
  }
  std::sort(targets.begin(), targets.end());
  return targets;
}

/// An entry without its value's tolerance.
template <int Dim>
ReferenceEntry entry_of(const Setup<Dim>& s, const std::string& scheme, Index i, const Output<Dim>& output) {
  ReferenceEntry e;
  e.id = reference_entry_id(unit_id("reference", s.spec.name, s.kernel.name(), scheme), static_cast<long>(i), output.name);
  e.case_name = s.spec.name;
  e.kernel = s.kernel.name();
  e.scheme = scheme;
  e.output = output.name;
  e.particle = static_cast<long>(i);
  e.h = h_of(s, i);
  return e;
}

}  // namespace

template <int Dim>
std::vector<ReferenceEntry> external_reference_entries(const Setup<Dim>& s, const Scheme<Dim, Real>& scheme, const ExternalSpec& ext,
                                                       const ReferenceCheck& check, const Tolerance& tol) {
  auto particles = s.particles;
  sample_field(particles, "f", reference_field<Dim>(check.field), true);
  const auto targets = reference_targets(s, check);
  const auto& f = particles.field("f");
  const auto prior_names = prior_gradient_columns<Dim>("f");
  std::vector<Vec<Dim, Real>> prior(particles.size(), Vec<Dim, Real>::Zero());
  for (std::size_t j = 0; j < particles.size(); ++j)
    for (int a = 0; a < Dim; ++a) prior[j][a] = particles.field(prior_names[static_cast<std::size_t>(a)])[j];
  const auto outputs = scheme.outputs();
  const auto v = run_external<Dim>(ext, protocol_particles<Dim>(particles, f, ext.needs_prior_gradient ? &prior : nullptr),
                                   s.kernel.name(), s.smoothing, output_names<Dim>(outputs),
                                   "case " + s.spec.name + ", kernel " + s.kernel.name() + ", reference field " + check.field.describe());
  const Real eps = static_cast<Real>(ext.epsilon);
  std::vector<ReferenceEntry> out;
  for (const Index i : targets) {
    // The weights of a subprocess scheme are not known: the round-off scale is that of the
    // reproduction check, max_j |f_j| / h^|a| over the neighbours (+ the prior gradient's term).
    Real big = 0;
    for (const Index j : s.neighbors.of(i)) big = std::max(big, std::fabs(f[j]));
    for (std::size_t o = 0; o < outputs.size(); ++o) {
      ReferenceEntry e = entry_of<Dim>(s, scheme.name(), i, outputs[o]);
      e.status = to_string(v.status[i]);
      e.cond = v.cond[i];
      e.value = v.values[i][o];
      if (v.status[i] == SolveStatus::ok) {
        const Real hi = h_of(s, i);
        Real scale = big / std::pow(hi, outputs[o].order());
        if (ext.needs_prior_gradient) scale += prior[i].cwiseAbs().maxCoeff() * std::pow(hi, 1 - outputs[o].order());
        e.tolerance = tolerance(tol, eps, e.cond, e.value, scale);
        e.cond_tolerance = tolerance(tol, eps, e.cond, e.cond, 0);
      } else {
        e.value = 0;
      }
      out.push_back(e);
    }
  }
  return out;
}

template <int Dim>
std::vector<ReferenceEntry> reference_entries(const Setup<Dim>& s, const Scheme<Dim, Real>& scheme, const ReferenceCheck& check,
                                              const Tolerance& tol) {
  auto particles = s.particles;
  sample_field(particles, "f", reference_field<Dim>(check.field), true);
  const auto outputs = scheme.outputs();
  const Real eps = static_cast<Real>(scheme_epsilon(scheme.name()));
  EvaluationRequest req;
  req.targets = reference_targets(s, check);
  const auto ev = evaluate(scheme, particles, s.neighbors, s.kernel, s.smoothing, req, default_cond_max<Real>());
  std::vector<ReferenceEntry> out;
  Stencil<Dim, Real> st;
  Weights<Dim, Real> w;
  const auto& f = particles.field("f");
  const auto prior_names = prior_gradient_columns<Dim>("f");
  for (std::size_t t = 0; t < ev.targets.size(); ++t) {
    const Index i = ev.targets[t];
    build_stencil(particles, s.neighbors, s.kernel, s.smoothing, i, scheme.kernel_order(), st);
    scheme.weights(st, w);
    for (std::size_t o = 0; o < outputs.size(); ++o) {
      ReferenceEntry e = entry_of<Dim>(s, scheme.name(), i, outputs[o]);
      e.status = to_string(ev.diagnostics[t].status);
      e.cond = ev.diagnostics[t].cond;
      e.value = ev.value(t, o);
      if (ev.diagnostics[t].status == SolveStatus::ok) {
        // Round-off scale (sum_k |phi_k|) max_k |f_k| (+ the prior terms): see docs/tolerances.md.
        Real weight_sum = 0, biggest = 0, mag = 0;
        for (std::size_t k = 0; k < st.size(); ++k) {
          weight_sum += std::fabs(w.at(o, k));
          biggest = std::max(biggest, std::fabs(f[st.j[k]]));
        }
        mag = weight_sum * biggest;
        if (!w.prior.empty()) {
          Vec<Dim, Real> g;
          for (int a = 0; a < Dim; ++a) g[a] = particles.field(prior_names[static_cast<std::size_t>(a)])[i];
          mag += prior_scale<Dim>(&w.prior[o * Dim], g);
        }
        e.tolerance = tolerance(tol, eps, e.cond, e.value, mag);
        e.cond_tolerance = tolerance(tol, eps, e.cond, e.cond, 0);
      }
      out.push_back(e);
    }
  }
  return out;
}

template <int Dim>
std::vector<ReferenceEntry> continuous_reference_entries(const Setup<Dim>& s, const Scheme<Dim, Real>& scheme,
                                                         const geometry::Interface<Dim>* interface, const ReferenceCheck& check,
                                                         const Tolerance& tol) {
  const auto outputs = scheme.outputs();
  const std::string builtin = continuous_form_of(scheme.name());
  const auto [lo, hi] = cell_box<Dim>(s.particles);
  const quadrature::Domain<Dim> domain{lo, hi, interface};
  const auto field = continuous_field<Dim>(check.field);
  constexpr Real eps = std::numeric_limits<double>::epsilon();
  // Per-particle h outside gather mode: h(y) from the case's field (run_cases skips a case without one).
  const auto h_field = s.smoothing.per_particle && s.smoothing.mode != HMode::gather
                           ? case_smoothing_field<Dim>(s.spec, s.h, s.smoothing.mode)
                           : std::nullopt;
  if (s.smoothing.per_particle && s.smoothing.mode != HMode::gather && !h_field)
    throw InputError("case '" + s.spec.name + "': its per-particle h is known at the particles only, and the continuous forms in " +
                     to_string(s.smoothing.mode) + " mode need h as a field of position");
  std::vector<ReferenceEntry> out;
  for (const Index i : reference_targets(s, check)) {
    const Vec<Dim, double> xi = s.particles.positions[i].template cast<double>();
    const auto h_i = static_cast<double>(h_of(s, i));
    const auto uniform = quadrature::SmoothingField<Dim>::uniform(h_i);
    const auto at = continuous_at<Dim>(builtin, s.kernel, h_field ? *h_field : uniform, h_i, domain, xi, field,
                                       kContinuousReferenceQuadrature, s.particles.sides[i]);
    for (std::size_t o = 0; o < outputs.size(); ++o) {
      ReferenceEntry e = entry_of<Dim>(s, scheme.name(), i, outputs[o]);
      e.id = reference_entry_id(unit_id("reference-continuous", s.spec.name, s.kernel.name(), scheme.name()), static_cast<long>(i),
                                outputs[o].name);
      e.cond = at.result.cond;
      if (at.result.singular) {
        e.status = "singular";
      } else if (!at.failure.empty() && at.result.cond > default_cond_max<double>()) {
        e.status = "ill-conditioned";
      } else if (!at.failure.empty()) {
        throw std::runtime_error("case '" + s.spec.name + "', particle " + std::to_string(i) + ": the continuous form of " + builtin +
                                 " cannot be stored: " + at.failure);
      } else {
        // Two evaluations of the same integrals, each within its estimated error of the exact
        // continuous value, plus each one's solve in double (docs/tolerances.md, "reference").
        e.value = at.result.values[o];
        e.tolerance = 2 * at.result.errors[o] + 2 * eps * at.result.cond * std::fabs(at.result.values[o]);
        e.cond_tolerance = tolerance(tol, eps, e.cond, e.cond, 0);
      }
      out.push_back(e);
    }
  }
  return out;
}

std::vector<CheckResult> compare_references(const std::string& file, const std::vector<ReferenceEntry>& computed,
                                            const std::function<bool(const std::string&)>& unit_selected,
                                            const std::map<std::string, int>& dimension_of_case) {
  ReferenceFile stored;
  try {
    stored = read_reference_file(file);
  } catch (const InputError& e) {
    return {error_result("reference/" + std::filesystem::path(file).stem().string(), "reference",
                         std::string(e.what()) + " (write it with: mfverify bless)")};
  }
  {
    std::map<std::string, const ReferenceEntry*> by_id;
    for (const auto& e : stored.entries) by_id[e.id] = &e;
    const Real eps_ratio = std::max(Real(1), std::numeric_limits<Real>::epsilon() / stored.epsilon);
    // One check per (case, kernel, scheme) unit.
    std::map<std::string, CheckResult> units;
    for (const auto& e : computed) {
      const std::string uid = reference_unit_of(e.id);
      auto& r = units[uid];
      if (r.id.empty()) {
        r.id = uid;
        r.type = uid.substr(0, uid.find('/'));  // reference, or reference-continuous
      }
      ++r.n_particles;
      const auto found = by_id.find(e.id);
      if (found == by_id.end()) {
        r.status = CheckStatus::error;
        if (r.message.empty()) r.message = "no stored reference for " + e.id + " in " + file + " (run mfverify bless)";
        continue;
      }
      const ReferenceEntry& ref = *found->second;
      if (ref.status != e.status) {
        r.status = CheckStatus::fail;
        if (r.message.empty()) r.message = e.id + ": stored status " + ref.status + ", computed " + e.status;
        continue;
      }
      if (e.status != "ok") continue;
      // The value as bless writes it must read back to the same bits (lib/core's formatting).
      if (parse_number<Real>(format_roundtrip(e.value)) != e.value) {
        if (r.status == CheckStatus::pass) r.status = CheckStatus::fail;
        if (r.message.empty()) r.message = fmt::format("{}: the value {} does not read back from its own formatting", e.id, format_roundtrip(e.value));
      }
      // The condition number the status is decided by: at its stored precision (half a unit of
      // its last stored digit, relative) and its round-off.
      const Real stored_precision = Real(0.5) * std::pow(Real(10), Real(1 - kStoredCondDigits));
      const Real cond_allowed = std::max(stored_precision * ref.cond, e.cond_tolerance * eps_ratio);
      if (std::fabs(e.cond - ref.cond) > cond_allowed) {
        if (r.status == CheckStatus::pass) r.status = CheckStatus::fail;
        if (r.message.empty())
          r.message = fmt::format("{}: stored condition number {}, computed {}", e.id, format_significant(ref.cond, kStoredCondDigits),
                                  format_significant(e.cond, kStoredCondDigits));
      }
      const Real allowed = ref.tolerance * eps_ratio;
      const Real diff = std::fabs(e.value - ref.value);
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
    for (const auto& e : computed) computed_ids.insert(e.id);
    for (const auto& e : stored.entries) {
      const std::string uid = reference_unit_of(e.id);
      if (computed_ids.count(e.id) || !unit_selected(uid)) continue;
      auto& r = units[uid];
      if (r.id.empty()) {
        r.id = uid;
        r.type = uid.substr(0, uid.find('/'));
      }
      // The unit ran but no longer produces this value (a lost output): a failure, not bad input.
      if (r.status == CheckStatus::pass) r.status = CheckStatus::fail;
      if (r.message.empty()) r.message = "stored reference " + e.id + " is no longer computed (a changed scheme or suite; if intended, run mfverify bless)";
    }
    std::vector<CheckResult> out;
    for (auto& [uid, r] : units) {
      const auto parts = split_id(uid);  // reference/<case>/<kernel>/<scheme>
      if (parts.size() == 4) {
        const auto d = dimension_of_case.find(parts[1]);
        r.dimension = d == dimension_of_case.end() ? 0 : d->second;
        r.case_name = parts[1];
        r.kernel = parts[2];
        r.scheme = parts[3];
      }
      out.push_back(r);
    }
    return out;
  }
}

template std::vector<ReferenceEntry> external_reference_entries<1>(const Setup<1>&, const Scheme<1, Real>&, const ExternalSpec&,
                                                                    const ReferenceCheck&, const Tolerance&);
template std::vector<ReferenceEntry> external_reference_entries<2>(const Setup<2>&, const Scheme<2, Real>&, const ExternalSpec&,
                                                                    const ReferenceCheck&, const Tolerance&);
template std::vector<ReferenceEntry> external_reference_entries<3>(const Setup<3>&, const Scheme<3, Real>&, const ExternalSpec&,
                                                                    const ReferenceCheck&, const Tolerance&);
template std::vector<ReferenceEntry> continuous_reference_entries<1>(const Setup<1>&, const Scheme<1, Real>&, const geometry::Interface<1>*,
                                                                      const ReferenceCheck&, const Tolerance&);
template std::vector<ReferenceEntry> continuous_reference_entries<2>(const Setup<2>&, const Scheme<2, Real>&, const geometry::Interface<2>*,
                                                                      const ReferenceCheck&, const Tolerance&);
template std::vector<ReferenceEntry> continuous_reference_entries<3>(const Setup<3>&, const Scheme<3, Real>&, const geometry::Interface<3>*,
                                                                      const ReferenceCheck&, const Tolerance&);
template std::vector<ReferenceEntry> reference_entries<1>(const Setup<1>&, const Scheme<1, Real>&, const ReferenceCheck&, const Tolerance&);
template std::vector<ReferenceEntry> reference_entries<2>(const Setup<2>&, const Scheme<2, Real>&, const ReferenceCheck&, const Tolerance&);
template std::vector<ReferenceEntry> reference_entries<3>(const Setup<3>&, const Scheme<3, Real>&, const ReferenceCheck&, const Tolerance&);

}  // namespace mfv::verify
