#include "mfv/verify/studies/convergence.hpp"

#include "mfv/core/error.hpp"
#include "mfv/core/format.hpp"
#include "mfv/core/parallel.hpp"
#include "mfv/verify/cases/interfaces.hpp"

#include "mfv/verify/cases/setup.hpp"
#include "mfv/verify/schemes/evaluate.hpp"
#include "mfv/verify/schemes/registry.hpp"
#include "mfv/geometry/classify.hpp"
#include "mfv/particles/periodic.hpp"
#include "mfv/schemes/operator.hpp"
#include "mfv/schemes/scheme.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <limits>

namespace mfv::verify {

namespace {


/// The scheme's values and diagnostics at the first n particles of one level (the rest are
/// periodic images): threads over chunks of particles, results in particle order (deterministic).
template <int Dim>
struct LevelValues {
  std::vector<Real> values;  ///< [particle * n_outputs + output]; NaN where not evaluated
  std::vector<Diagnostics<Real>> diagnostics;
};

template <int Dim>
LevelValues<Dim> evaluate_level(const Scheme<Dim, Real>& scheme, const ParticleSet<Dim, Real>& particles,
                                const NeighborLists& neighbors, const Kernel& kernel, const Smoothing<Real>& h, std::size_t n, int level,
                                int levels, const Progress& progress) {
  const std::size_t n_out = scheme.outputs().size();
  LevelValues<Dim> lv{std::vector<Real>(n * n_out, std::numeric_limits<Real>::quiet_NaN()), std::vector<Diagnostics<Real>>(n)};
  if (find_external(scheme.name())) {  // a subprocess scheme: one call on the whole level
    EvaluationRequest req;
    for (std::size_t i = 0; i < n; ++i)
      if (!particles.is_wall(i)) req.targets.push_back(static_cast<Index>(i));
    const auto ev = evaluate_scheme<Dim>(scheme.name(), particles, neighbors, kernel, h, req, default_cond_max<Real>(),
                                         fmt::format("convergence level {}, {} particles", level, n));
    for (std::size_t t = 0; t < ev.targets.size(); ++t) {
      lv.diagnostics[ev.targets[t]] = ev.diagnostics[t];
      for (std::size_t o = 0; o < n_out; ++o) lv.values[ev.targets[t] * n_out + o] = ev.value(t, o);
    }
    if (progress) progress(level, levels, 1.0);
    return lv;
  }
  const std::size_t chunk = std::max<std::size_t>(256, n / 64);
  const long n_chunks = static_cast<long>((n + chunk - 1) / chunk);
  std::atomic<long> done{0};
  ExceptionCollector errors;
#pragma omp parallel for schedule(dynamic, 1)
  for (long ch = 0; ch < n_chunks; ++ch) {
    errors.run(ch, [&] {
      EvaluationRequest req;
      for (std::size_t i = static_cast<std::size_t>(ch) * chunk; i < std::min(n, static_cast<std::size_t>(ch + 1) * chunk); ++i)
        if (!particles.is_wall(i)) req.targets.push_back(static_cast<Index>(i));
      if (req.targets.empty()) return;  // a chunk of wall particles only
      const auto ev = evaluate(scheme, particles, neighbors, kernel, h, req, default_cond_max<Real>());
      for (std::size_t t = 0; t < ev.targets.size(); ++t) {
        lv.diagnostics[ev.targets[t]] = ev.diagnostics[t];
        for (std::size_t o = 0; o < n_out; ++o) lv.values[ev.targets[t] * n_out + o] = ev.value(t, o);
      }
      const long k = ++done;
      if (progress) {
#pragma omp critical(mfv_progress)
        progress(level, levels, static_cast<double>(k) / static_cast<double>(n_chunks));
      }
    });
  }
  errors.rethrow();
  return lv;
}

/// What a study judges: the operator's columns of the scheme that computes it, and the field
/// per component.
template <int Dim>
struct StudyOperator {
  std::unique_ptr<Scheme<Dim, Real>> scheme;
  std::vector<OperatorColumn> columns;
  std::vector<PiecewisePolynomial<Dim, Real>> fields;  ///< one per component
  std::vector<int> degree;                             ///< |a| of each column
};

/// The error norms per class and column of one level (convergence.hpp: Linf, L1, L2 weighted by
/// volume) and their round-off floors, 64 cond eps max_j |f_j| / h^|a| over the particles (the
/// largest component), h the particle's own with per-particle h; only the first n_originals
/// particles (the rest are periodic images), wall particles left out.
template <int Dim>
std::map<ParticleClass, std::vector<Norms>> level_norms(const ParticleSet<Dim, Real>& particles, std::size_t n_originals,
                                                         const NeighborLists& neighbors, const std::vector<ParticleClass>& classes,
                                                         const StudyOperator<Dim>& op, const std::vector<std::vector<Real>>& component_values,
                                                         const LevelValues<Dim>& lv, const Smoothing<Real>& smoothing) {
  const Real eps = std::numeric_limits<Real>::epsilon();
  const auto outputs = op.scheme->outputs();
  const std::size_t n_col = op.columns.size();
  struct Acc {
    Real linf = 0, l1 = 0, l2 = 0, vol = 0, floor = 0;
    std::size_t particles = 0, not_evaluated = 0;
  };
  std::map<ParticleClass, std::vector<Acc>> acc;
  for (std::size_t i = 0; i < n_originals; ++i) {
    if (particles.is_wall(i)) continue;
    const Real h = smoothing.per_particle ? particles.h[i] : smoothing.h;
    auto& a = acc[classes[i]];
    if (a.empty()) a.resize(n_col);
    if (lv.diagnostics[i].status != SolveStatus::ok) {
      for (auto& x : a) ++x.not_evaluated;
      continue;
    }
    Real big = 0;
    for (const auto& f : component_values)
      for (const Index j : neighbors.of(i)) big = std::max(big, std::fabs(f[j]));
    for (std::size_t o = 0; o < n_col; ++o) {
      Real exact = 0;
      for (const auto& t : op.columns[o].terms)
        exact += static_cast<Real>(t.coefficient) *
                 op.fields[static_cast<std::size_t>(t.component)].exact(outputs[t.output], particles.positions[i], particles.sides[i]);
      const Real e = std::fabs(lv.values[i * n_col + o] - exact);
      auto& x = a[o];
      ++x.particles;
      x.linf = std::max(x.linf, e);
      x.l1 += particles.volumes[i] * e;
      x.l2 += particles.volumes[i] * e * e;
      x.vol += particles.volumes[i];
      x.floor = std::max(x.floor, 64 * lv.diagnostics[i].cond * eps * big / std::pow(h, op.degree[o]));
    }
  }
  std::map<ParticleClass, std::vector<Norms>> norms;
  for (auto& [cls, a] : acc) {
    auto& out = norms[cls];
    for (const auto& x : a) {
      Norms nm;
      nm.particles = x.particles;
      nm.not_evaluated = x.not_evaluated;
      nm.linf = static_cast<double>(x.linf);
      nm.l1 = x.vol > 0 ? static_cast<double>(x.l1 / x.vol) : 0;
      nm.l2 = x.vol > 0 ? static_cast<double>(std::sqrt(x.l2 / x.vol)) : 0;
      nm.floor = static_cast<double>(x.floor);
      out.push_back(nm);
    }
  }
  return norms;
}

/// The columns from the scheme's values on each component: sum_t coefficient_t value_t, NaN where
/// a component is; the diagnostics the worst over the components (the same stencil for all).
template <int Dim>
LevelValues<Dim> combine_columns(const StudyOperator<Dim>& op, std::size_t n_outputs, const std::vector<LevelValues<Dim>>& per_component) {
  const std::size_t n = per_component.front().diagnostics.size(), n_col = op.columns.size();
  LevelValues<Dim> out{std::vector<Real>(n * n_col), per_component.front().diagnostics};
  for (std::size_t i = 0; i < n; ++i) {
    for (const auto& c : per_component) {
      out.diagnostics[i].status = std::max(out.diagnostics[i].status, c.diagnostics[i].status);
      out.diagnostics[i].cond = std::max(out.diagnostics[i].cond, c.diagnostics[i].cond);
    }
    for (std::size_t o = 0; o < n_col; ++o) {
      Real v = 0;
      for (const auto& t : op.columns[o].terms)
        v += static_cast<Real>(t.coefficient) * per_component[static_cast<std::size_t>(t.component)].values[i * n_outputs + t.output];
      out.values[i * n_col + o] = v;
    }
  }
  return out;
}

/// The particles of level l (a periodic axis keeps its box: count 2^l particles; another keeps
/// its ends: (count - 1) 2^l + 1). A graded lattice keeps its stretch: the ratio of level l is
/// grading^(2^-l), so that 2^l spacings of level l span one of level 0 (to the order of the ratio's
/// logarithm) and h_j, following the local spacing, halves with dx everywhere.
CaseSpec level_case(const StudySpec& spec, int level) {
  CaseSpec c = spec.base;
  if (c.step > 1)
    throw InputError("convergence study on case '" + c.name + "': a sharp grading (step) cannot be refined keeping its ends; use grading");
  c.grading = std::pow(spec.base.grading, Real(1) / static_cast<Real>(1 << level));
  for (std::size_t a = 0; a < c.count.size(); ++a)
    c.count[a] = c.periodic[a] ? c.count[a] * (1 << level) : (c.count[a] - 1) * (1 << level) + 1;
  c.dx = spec.base.dx / static_cast<Real>(1 << level);
  c.seed = spec.base.seed + static_cast<std::uint64_t>(level);
  return c;
}

/// InputError unless the field takes the same value at every periodic image as at its original
/// (to 1e-12 of the field's scale: a periodic field sampled at shifted arguments).
template <int Dim>
void require_periodic_field(const ParticleSet<Dim, Real>& extended, const std::vector<Index>& origin, std::size_t n_originals,
                            const PiecewisePolynomial<Dim, Real>& field, const std::vector<Real>& values, const std::string& what) {
  Real scale = 0;
  for (std::size_t j = 0; j < n_originals; ++j) scale = std::max(scale, std::fabs(values[j]));
  for (std::size_t r = n_originals; r < extended.size(); ++r) {
    const Real at_image = field.derivative(MultiIndex<Dim>{}, extended.positions[r], extended.sides[r]);
    if (std::fabs(at_image - values[origin[r]]) > Real(1e-12) * std::max(scale, Real(1)))
      throw InputError(fmt::format("convergence study: the field {} is not periodic on the box: {} at particle {}, {} at its image "
                                   "(a periodic case needs a periodic field, e.g. sin(6.283185307179586*x))",
                                   what, format_significant(values[origin[r]], 10), origin[r], format_significant(at_image, 10)));
  }
}

/// Level `level` of the study: its lattice (level_case), h, and the norms of the operator's columns.
template <int Dim>
StudyLevel run_level(const StudySpec& spec, const StudyOperator<Dim>& op, const Kernel& kernel,
                     const geometry::Interface<Dim>* iface, const std::vector<std::string>& field_names, int level,
                     const Progress& progress) {
  const auto t0 = std::chrono::steady_clock::now();
  const CaseSpec c = level_case(spec, level);
  auto particles = case_particles<Dim>(c, iface);
  const std::size_t n = particles.size();
  const Real h0 = spec.base.h_for(kernel.support());
  const Real h = spec.fixed_h ? h0 : c.h_for(kernel.support());
  Real radius = Real(kernel.support()) * h;
  Smoothing<Real> smoothing(h);
  if (c.h_per_particle) {
    // h following the level's local spacing: the case's rule at every level.
    give_case_smoothing_lengths(c, particles, h);
    smoothing = Smoothing<Real>::variable(c.h_mode, h);
    radius = Real(kernel.support()) * *std::max_element(particles.h.begin(), particles.h.end());
  }
  std::vector<Index> origin;
  if (c.is_periodic()) particles = with_periodic_images(particles, case_periodic_box<Dim>(c), radius, "case '" + c.name + "'", &origin);
  auto neighbors = find_neighbors_for<Dim, Real>(particles, kernel, smoothing);
  std::vector<int> blocked;
  const auto& scheme = *op.scheme;
  if (iface && iface->visibility) {
    if (find_external(scheme.name()))
      throw InputError("convergence study of '" + scheme.name() + "' on case '" + spec.base.name +
                       "': its neighbour lists are filtered by visibility (a crack), which the subprocess protocol cannot pass on");
    neighbors = geometry::filter_by_visibility<Dim, Real>(neighbors, particles.positions, *iface, &blocked);
  }
  auto classes = c.h_per_particle
                     ? classify_particles<Dim, Real>(particles, neighbors,
                                                     std::span<const Real>(support_reach<Real>(support_radii(particles, kernel), neighbors, c.h_mode)),
                                                     blocked.empty() ? nullptr : &blocked, c.periodic)
                     : classify_particles(particles, neighbors, radius, blocked.empty() ? nullptr : &blocked, c.periodic);
  classes.resize(n);
  // The scheme on each component in turn as the field f (its exact gradient as the prior one),
  // sampled at the originals and copied to their images.
  std::vector<LevelValues<Dim>> per_component;
  std::vector<std::vector<Real>> component_values;
  for (std::size_t k = 0; k < op.fields.size(); ++k) {
    ParticleSet<Dim, Real> originals;
    originals.positions.assign(particles.positions.begin(), particles.positions.begin() + static_cast<long>(n));
    originals.volumes.assign(particles.volumes.begin(), particles.volumes.begin() + static_cast<long>(n));
    originals.sides.assign(particles.sides.begin(), particles.sides.begin() + static_cast<long>(n));
    originals.sides_given = particles.sides_given;
    sample_field(originals, "f", op.fields[k], true);
    for (const auto& name : originals.field_names) {
      auto& col = particles.set_field(name);
      const auto& from = originals.field(name);
      for (std::size_t r = 0; r < particles.size(); ++r) col[r] = from[origin.empty() ? r : origin[r]];
    }
    if (!origin.empty()) require_periodic_field(particles, origin, n, op.fields[k], particles.field("f"), field_names[k]);
    per_component.push_back(evaluate_level<Dim>(scheme, particles, neighbors, kernel, smoothing, n, level, spec.levels, progress));
    component_values.push_back(particles.field("f"));
  }
  const auto values = combine_columns(op, scheme.outputs().size(), per_component);
  StudyLevel lv;
  lv.dx = static_cast<double>(c.dx);
  lv.h = static_cast<double>(h);
  lv.n_particles = n;
  lv.norms = level_norms<Dim>(particles, n, neighbors, classes, op, component_values, values, smoothing);
  lv.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return lv;
}

/// Orders per class and column, over the levels where the class occurs at every level, judged
/// against the expected order (claim + 1 - |a|, the claim of a column the lowest of the outputs it
/// reads; 0 at fixed h; or the study's override).
template <int Dim>
void fit_study_orders(const StudyOperator<Dim>& op, StudyResult& res) {
  const auto& spec = res.spec;
  const auto& scheme = *op.scheme;
  const auto outputs = scheme.outputs();
  const auto claims_piecewise = scheme.piecewise_by_side();
  for (const auto cls : spec.base.classes) {
    bool everywhere = true;
    for (const auto& lv : res.levels) everywhere = everywhere && lv.norms.count(cls) && lv.norms.at(cls)[0].particles > 0;
    if (!everywhere) continue;
    auto& fits = res.orders[cls];
    for (std::size_t o = 0; o < op.columns.size(); ++o) {
      std::vector<double> hs, e2, einf, fl;
      for (const auto& lv : res.levels) {
        hs.push_back(spec.fixed_h ? lv.dx : lv.h);
        e2.push_back(lv.norms.at(cls)[o].l2);
        einf.push_back(lv.norms.at(cls)[o].linf);
        fl.push_back(lv.norms.at(cls)[o].floor);
      }
      OrderFit fit = fit_orders(hs, e2, fl);
      fit.least_squares_linf = fit_orders(hs, einf, fl).least_squares;
      const auto it = spec.expected.find(res.outputs[o]);
      if (it != spec.expected.end()) {
        fit.expected = it->second;
      } else if (spec.fixed_h) {
        fit.expected = 0;  // dx -> 0 at fixed h: the error tends to the smoothing error
      } else {
        int claim = std::numeric_limits<int>::max();
        for (const auto& t : op.columns[o].terms) claim = std::min(claim, scheme.claimed_degree(outputs[t.output]));
        if (cls == ParticleClass::interface && !claims_piecewise) claim = -1;
        fit.expected = claim + 1 - res.output_degree[o];
      }
      fit.two_sided = std::find(spec.two_sided.begin(), spec.two_sided.end(), to_string(cls)) != spec.two_sided.end();
      fit.within_band = fit.n_used >= 2 && (fit.two_sided ? std::fabs(fit.least_squares - fit.expected) <= spec.band
                                                          : fit.least_squares >= fit.expected - spec.band);
      // Exact to round-off at every level (reproduced field): no order to measure; passes if
      // the scheme claims the field.
      if (fit.n_used < 2 && fit.why.find("round-off") != std::string::npos) fit.within_band = true;
      fits.push_back(fit);
    }
  }
}

template <int Dim>
StudyResult run_study_dim(const StudySpec& spec, const Progress& progress) {
  StudyResult res;
  res.spec = spec;
  res.dimension = Dim;
  const auto kernel = Kernel::from_name(spec.kernel);
  StudyOperator<Dim> op;
  op.scheme = separate_operator_scheme<Dim>(spec.scheme, spec.op);
  if (!op.scheme) op.scheme = find_scheme<Dim>(spec.scheme);
  check_kernel_supports(kernel, op.scheme->kernel_order(), op.scheme->name());
  const auto outputs = op.scheme->outputs();
  op.columns = operator_columns<Dim>(spec.scheme, outputs, spec.op);
  const int n_components = operator_components(spec.op, Dim);
  std::vector<std::string> field_names;
  if (n_components == 1) {
    op.fields.push_back(reference_field<Dim>(spec.field));
    field_names.push_back("'" + spec.field.describe() + "'");
  } else {
    if (static_cast<int>(spec.components.size()) != n_components)
      throw InputError(fmt::format("convergence study of the {}: expected {} field components (one per axis), got {}", to_string(spec.op),
                                   n_components, spec.components.size()));
    for (std::size_t k = 0; k < spec.components.size(); ++k) {
      op.fields.push_back(reference_field<Dim>(spec.components[k]));
      field_names.push_back(fmt::format("component {} '{}'", "uvw"[k], spec.components[k].describe()));
    }
  }
  for (const auto& q : op.columns) {
    res.outputs.push_back(q.name);
    op.degree.push_back(outputs[q.terms.front().output].order());
    res.output_degree.push_back(op.degree.back());
  }
  for (const auto& [name, v] : spec.expected)
    if (std::find(res.outputs.begin(), res.outputs.end(), name) == res.outputs.end())
      throw InputError("convergence study: expected order given for '" + name + "', not an output of " + spec.scheme +
                       (spec.op == Operator::derivatives ? std::string() : std::string(" (the ") + to_string(spec.op) + ")"));
  const auto iface = spec.base.interface ? make_interface<Dim>(*spec.base.interface) : nullptr;
  if (iface && spec.base.is_periodic()) throw InputError("case '" + spec.base.name + "': periodic with an interface (an interface is not periodic)");
  for (int level = 0; level < spec.levels; ++level)
    res.levels.push_back(run_level<Dim>(spec, op, kernel, iface.get(), field_names, level, progress));
  fit_study_orders<Dim>(op, res);
  return res;
}

}  // namespace

OrderFit fit_orders(const std::vector<double>& h, const std::vector<double>& e, const std::vector<double>& floor) {
  OrderFit fit;
  const std::size_t n = h.size();
  fit.pairwise.assign(n > 0 ? n - 1 : 0, std::nan(""));
  for (std::size_t k = 0; k + 1 < n; ++k)
    if (e[k] > 0 && e[k + 1] > 0) fit.pairwise[k] = std::log(e[k] / e[k + 1]) / std::log(h[k] / h[k + 1]);
  // Usable levels: above 100x their round-off floor.
  std::vector<std::size_t> usable;
  std::string at_floor;
  for (std::size_t k = 0; k < n; ++k) {
    if (std::isfinite(e[k]) && e[k] > 100 * floor[k]) usable.push_back(k);
    else at_floor += (at_floor.empty() ? "" : ", ") + std::to_string(k);
  }
  if (!at_floor.empty()) fit.why = "level(s) " + at_floor + " at the round-off floor; ";
  if (usable.size() < 2) {
    fit.why += "fewer than two levels above the round-off floor";
    fit.least_squares = std::nan("");
    return fit;
  }
  // The asymptotic range: from the finest usable level towards coarser ones while each new
  // level's pairwise order stays within 0.5 of the fit so far.
  const auto lsq = [&](std::size_t from) {
    double sx = 0, sy = 0, sxx = 0, sxy = 0;
    double m = 0;
    for (std::size_t u = from; u < usable.size(); ++u) {
      const double x = std::log(h[usable[u]]), y = std::log(e[usable[u]]);
      sx += x, sy += y, sxx += x * x, sxy += x * y, m += 1;
    }
    return (m * sxy - sx * sy) / (m * sxx - sx * sx);
  };
  std::size_t from = usable.size() - 2;
  double slope = lsq(from);
  while (from > 0) {
    const std::size_t a = usable[from - 1], b = usable[from];
    const double pair = std::log(e[a] / e[b]) / std::log(h[a] / h[b]);
    if (std::fabs(pair - slope) > 0.5) break;
    --from;
    slope = lsq(from);
  }
  fit.least_squares = slope;
  fit.first_level = static_cast<int>(usable[from]);
  fit.n_used = static_cast<int>(usable.size() - from);
  if (from > 0) fit.why += "level(s) before " + std::to_string(usable[from]) + " pre-asymptotic (pairwise order off by > 0.5)";
  return fit;
}

std::string study_label(const StudySpec& spec) {
  return spec.op == Operator::derivatives ? spec.scheme : spec.scheme + " " + to_string(spec.op);
}

StudyResult run_study(const StudySpec& spec, const Progress& progress) {
  if (spec.base.generator != "lattice") throw InputError("convergence study: case '" + spec.base.name + "' is not a lattice");
  if (spec.levels < 2 || spec.levels > 12) throw InputError("convergence study: levels must be 2..12");
  switch (spec.base.dimension) {
    case 1: return run_study_dim<1>(spec, progress);
    case 2: return run_study_dim<2>(spec, progress);
    default: return run_study_dim<3>(spec, progress);
  }
}

Gci grid_convergence_index(double h1, double h2, double h3, double phi1, double phi2, double phi3) {
  Gci g;
  g.r21 = h2 / h1;
  g.r32 = h3 / h2;
  const double e21 = phi2 - phi1, e32 = phi3 - phi2;
  const double s = e32 / e21 >= 0 ? 1 : -1;
  g.oscillatory = s < 0;
  double p = std::fabs(std::log(std::fabs(e32 / e21))) / std::log(g.r21);
  for (int it = 0; it < 200; ++it) {
    const double q = std::log((std::pow(g.r21, p) - s) / (std::pow(g.r32, p) - s));
    const double next = std::fabs(std::log(std::fabs(e32 / e21)) + q) / std::log(g.r21);
    if (std::fabs(next - p) < 1e-12) {
      p = next;
      g.converged = true;
      break;
    }
    p = next;
  }
  g.p = p;
  const double rp = std::pow(g.r21, p);
  g.phi_ext = (rp * phi1 - phi2) / (rp - 1);
  g.e_a = std::fabs((phi1 - phi2) / phi1);
  g.e_ext = std::fabs((g.phi_ext - phi1) / g.phi_ext);
  g.gci_fine = 1.25 * g.e_a / (rp - 1);
  return g;
}

std::string study_markdown(const StudyResult& r, bool with_time) {
  std::string periodic;
  for (std::size_t a = 0; a < 3; ++a)
    if (r.spec.base.periodic[a]) periodic += std::string(periodic.empty() ? ", periodic in " : ", ") + "xyz"[a];
  std::string md = fmt::format("### {} with {} on case '{}' ({}D, {}{})\n\n", study_label(r.spec), r.spec.kernel, r.spec.base.name,
                               r.dimension, r.spec.fixed_h ? "dx -> 0 at fixed h" : "dx/h fixed", periodic);
  if (r.spec.op != Operator::derivatives) {
    md += "Field: ";
    if (r.spec.components.empty()) md += "`" + r.spec.field.describe() + "`";
    for (std::size_t k = 0; k < r.spec.components.size(); ++k)
      md += fmt::format("{}{} = `{}`", k ? ", " : "", "uvw"[k], r.spec.components[k].describe());
    md += ".\n\n";
  }
  // The perturbation of level l is drawn from SplitMix64(seed + l) (run_study): recorded here so
  // that every level can be regenerated (`mfverify generate lattice ... --perturb --seed`).
  md += with_time ? "| level | particles | dx | h | perturbation (x dx) | seed | not evaluated | seconds |\n|---|---|---|---|---|---|---|---|\n"
                  : "| level | particles | dx | h | perturbation (x dx) | seed | not evaluated |\n|---|---|---|---|---|---|---|\n";
  for (std::size_t l = 0; l < r.levels.size(); ++l) {
    std::size_t missing = 0;  // particles without a value (singular or ill-conditioned), output 0 of every class
    for (const auto& [cls, norms] : r.levels[l].norms)
      if (!norms.empty()) missing += norms.front().not_evaluated;
    const bool random = r.spec.base.perturbation > 0;
    md += fmt::format("| {} | {} | {:.4g} | {:.4g} | {} | {} | {} |{}\n", l, r.levels[l].n_particles, r.levels[l].dx, r.levels[l].h,
                      random ? format_significant(static_cast<double>(r.spec.base.perturbation), 6) : std::string("0"),
                      random ? std::to_string(r.spec.base.seed + l) : std::string("-"), missing,
                      with_time ? fmt::format(" {:.2f} |", r.levels[l].seconds) : std::string());
  }
  md += "\n";
  for (const auto& [cls, fits] : r.orders) {
    md += fmt::format("**{}** — L2 per level, pairwise orders, least-squares order over the asymptotic range (of L2; "
                      "of Linf for information), expected order (claim + 1 - |a|), verdict:\n\n",
                      to_string(cls));
    md += "| output | L2 per level | Linf (finest) | L1 (finest) | pairwise (L2) | least squares (L2) | (Linf) | expected | band | levels fitted (left out: why) |\n";
    md += "|---|---|---|---|---|---|---|---|---|---|\n";
    for (std::size_t o = 0; o < fits.size(); ++o) {
      std::string linf, pair;
      for (const auto& lv : r.levels) linf += (linf.empty() ? "" : ", ") + format_significant(lv.norms.at(cls)[o].l2, 3);
      for (const double p : fits[o].pairwise) pair += (pair.empty() ? "" : ", ") + (std::isnan(p) ? std::string("-") : format_significant(p, 3));
      const auto& fin = r.levels.back().norms.at(cls)[o];
      const auto num = [](double v) { return std::isnan(v) ? std::string("-") : format_significant(v, 3); };
      const std::string used = fits[o].n_used >= 2 ? fmt::format("{}..{}", fits[o].first_level, r.levels.size() - 1) : "none";
      std::string why = fits[o].why;
      for (auto& ch : why)
        if (ch == '|') ch = '/';
      md += fmt::format("| {} | {} | {} | {} | {} | {} | {} | {:g} | {} | {}{} |\n", r.outputs[o], linf, format_significant(fin.linf, 3),
                        format_significant(fin.l1, 3), pair, num(fits[o].least_squares), num(fits[o].least_squares_linf),
                        fits[o].expected, fits[o].within_band ? (fits[o].two_sided ? "within" : "at least") : "**OUTSIDE**", used,
                        why.empty() ? "" : " (" + why + ")");
    }
    md += "\n";
  }
  return md;
}

}  // namespace mfv::verify
