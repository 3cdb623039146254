#include "mfv/verify/studies/decomposition.hpp"

#include "mfv/core/error.hpp"
#include "mfv/core/format.hpp"
#include "mfv/fields/polynomial.hpp"
#include "mfv/geometry/classify.hpp"
#include "mfv/particles/generators.hpp"
#include "mfv/quadrature/continuous.hpp"
#include "mfv/schemes/scheme.hpp"
#include "mfv/schemes/stencil.hpp"
#include "mfv/verify/schemes/evaluate.hpp"
#include "mfv/verify/schemes/registry.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace mfv::verify {

namespace {

template <int Dim, typename S>
PiecewisePolynomial<Dim, S> polynomial_field(const FieldSpec& f) {
  if (!f.seed_function.empty()) return seed_function<Dim, S>(f.seed_function);
  if (!f.everywhere.empty()) return PiecewisePolynomial<Dim, S>(Polynomial<Dim, S>::parse(f.everywhere));
  PiecewisePolynomial<Dim, S> p;
  for (const auto& [side, text] : f.by_side) p.on_side(side, Polynomial<Dim, S>::parse(text));
  return p;
}

}  // namespace

template <int Dim>
quadrature::Field<Dim> continuous_field(const FieldSpec& field) {
  const auto p = polynomial_field<Dim, double>(field);
  return {[p](const Vec<Dim, double>& y, int side) { return p.derivative(MultiIndex<Dim>{}, y, side); },
          [p](const Vec<Dim, double>& y, int side) {
            Vec<Dim, double> g;
            for (int a = 0; a < Dim; ++a) {
              MultiIndex<Dim> e{};
              e[static_cast<std::size_t>(a)] = 1;
              g[a] = p.derivative(e, y, side);
            }
            return g;
          }};
}

template <int Dim>
ContinuousAt<Dim> continuous_at(const std::string& builtin, const Kernel& kernel, const quadrature::SmoothingField<Dim>& smoothing,
                                double h_of_x, const quadrature::Domain<Dim>& domain, const Vec<Dim, double>& x,
                                const quadrature::Field<Dim>& field, const quadrature::Tolerance& tol, int side) {
  ContinuousAt<Dim> out;
  try {
    out.result = quadrature::continuous_evaluate<Dim>(builtin, kernel, smoothing, domain, x, field, tol, side, h_of_x);
    if (!out.result.report.ok()) out.failure = "quadrature: " + out.result.report.message;
    if (out.result.singular) out.failure = "continuous system singular";
    else if (out.result.cond > default_cond_max<double>())
      out.failure = "continuous system ill-conditioned (cond " + format_significant(out.result.cond, 3) + " above 1/sqrt(eps) of double)";
  } catch (const InputError& e) {
    out.failure = e.what();
  }
  return out;
}

template <int Dim>
quadrature::SmoothingField<Dim> expression_smoothing_field(const std::string& text, HMode mode, const std::string& where) {
  Polynomial<Dim, double> p;
  try {
    p = Polynomial<Dim, double>::parse(text);
  } catch (const InputError& e) {
    throw InputError(where + ": " + e.what());
  }
  quadrature::SmoothingField<Dim> f;
  f.mode = mode;
  f.h = [p](const Vec<Dim, double>& y) { return p.value(y); };
  f.bound = [p](const Vec<Dim, double>& lo, const Vec<Dim, double>& hi) {
    using Kind = typename Polynomial<Dim, double>::Factor::Kind;
    double b = 0;
    for (const auto& t : p.terms()) {
      double m = std::fabs(t.coefficient);
      for (int a = 0; a < Dim; ++a)
        m *= std::pow(std::max(std::fabs(lo[a]), std::fabs(hi[a])), t.exponent[static_cast<std::size_t>(a)]);
      for (const auto& g : t.factors)
        if (g.kind == Kind::exp) m *= std::exp(std::max(g.k * lo[g.axis], g.k * hi[g.axis]) + g.phase);
      b += m;
    }
    return b;
  };
  return f;
}

template <int Dim>
std::optional<quadrature::SmoothingField<Dim>> case_smoothing_field(const CaseSpec& spec, Real h, HMode mode) {
  if (!spec.h_per_particle || spec.generator != "lattice") return std::nullopt;
  const double eta = static_cast<double>(h / spec.dx), dx = static_cast<double>(spec.dx);
  quadrature::SmoothingField<Dim> f;
  f.mode = mode;
  if (spec.step > 1) {
    // The fine half's last cell ends at (count_x / 2) dx - dx / 2 (cells centred on k dx).
    const double plane = (spec.count[0] / 2) * dx - dx / 2, fine = eta * dx, wide = eta * spec.step * dx;
    f.h = [=](const Vec<Dim, double>& y) { return y[0] < plane ? fine : wide; };
    f.bound = [=](const Vec<Dim, double>&, const Vec<Dim, double>& hi) { return hi[0] < plane ? fine : wide; };
    f.breaks = {{0, plane}};
    return f;
  }
  // The coordinate of the last but one particle per axis, summed as the generator sums it.
  const double ratio = static_cast<double>(spec.grading);
  std::array<double, 3> last{0, 0, 0};
  for (int a = 0; a < Dim; ++a) {
    double x = 0, step = dx;
    for (int k = 0; k + 2 < spec.count[static_cast<std::size_t>(a)]; ++k) {
      x += step;
      step *= ratio;
    }
    last[static_cast<std::size_t>(a)] = x;
  }
  const auto h_at = [=](const Vec<Dim, double>& y) {
    double v = 1;
    for (int a = 0; a < Dim; ++a) v *= dx + (ratio - 1) * std::clamp(y[a], 0.0, last[static_cast<std::size_t>(a)]);
    return eta * (Dim == 1 ? v : std::pow(v, 1.0 / Dim));
  };
  f.h = h_at;
  // Kinks where the widths stop growing: below the first particle and beyond the last but one.
  if (ratio != 1)
    for (int a = 0; a < Dim; ++a) {
      f.breaks.emplace_back(a, 0.0);
      f.breaks.emplace_back(a, last[static_cast<std::size_t>(a)]);
    }
  // Nondecreasing along every axis: the largest at the box's upper corner.
  f.bound = [=](const Vec<Dim, double>&, const Vec<Dim, double>& hi) { return h_at(hi); };
  return f;
}

template <int Dim>
std::pair<Vec<Dim, double>, Vec<Dim, double>> cell_box(const ParticleSet<Dim, Real>& particles) {
  Vec<Dim, Real> lo = particles.positions[0], hi = lo;
  Real volume = 0;
  for (std::size_t j = 0; j < particles.size(); ++j) {
    lo = lo.cwiseMin(particles.positions[j]);
    hi = hi.cwiseMax(particles.positions[j]);
    volume += particles.volumes[j];
  }
  const Real spacing = std::pow(volume / static_cast<Real>(particles.size()), 1.0L / Dim);
  return {(lo.array() - spacing / 2).matrix().template cast<double>(), (hi.array() + spacing / 2).matrix().template cast<double>()};
}

std::vector<DecompositionRow> combine_decomposition(const std::vector<OperatorColumn>& columns,
                                                    const std::vector<std::string>& outputs,
                                                    const std::vector<std::vector<DecompositionRow>>& per_component) {
  const std::size_t n_out = outputs.size();
  if (per_component.empty() || n_out == 0 || per_component.front().size() % n_out != 0)
    throw std::invalid_argument("combine_decomposition: rows do not match the outputs");
  const std::size_t n_particles = per_component.front().size() / n_out;
  for (const auto& rows : per_component)
    if (rows.size() != n_particles * n_out) throw std::invalid_argument("combine_decomposition: components differ in rows");
  std::vector<DecompositionRow> out;
  for (std::size_t p = 0; p < n_particles; ++p)
    for (const auto& col : columns) {
      DecompositionRow r;
      const auto& first = per_component.front()[p * n_out];
      r.particle = first.particle;
      r.particle_class = first.particle_class;
      r.output = col.name;
      r.status = "ok";
      double continuous = 0;
      for (const auto& t : col.terms) {
        const auto c = static_cast<std::size_t>(t.component);
        if (c >= per_component.size() || t.output >= n_out) throw std::invalid_argument("combine_decomposition: term out of range");
        const auto& q = per_component[c][p * n_out + t.output];
        if (q.particle != r.particle || q.output != outputs[t.output])
          throw std::invalid_argument("combine_decomposition: rows out of order");
        r.exact += static_cast<Real>(t.coefficient) * q.exact;
        r.discrete += static_cast<Real>(t.coefficient) * q.discrete;
        continuous += t.coefficient * q.continuous;
        r.quadrature_error += std::abs(t.coefficient) * q.quadrature_error;
        r.discrete_cond = std::max(r.discrete_cond, q.discrete_cond);
        r.continuous_cond = std::max(r.continuous_cond, q.continuous_cond);
        r.quadrature_fallbacks += q.quadrature_fallbacks;
        r.quadrature_rounding += q.quadrature_rounding;
        if (r.status == "ok" && q.status != "ok") r.status = q.status;
      }
      r.continuous = continuous;
      r.smoothing = continuous - static_cast<double>(r.exact);
      r.discretisation = static_cast<double>(r.discrete - static_cast<Real>(continuous));
      r.total = static_cast<double>(r.discrete - r.exact);
      out.push_back(r);
    }
  return out;
}

std::string continuous_form_of(const std::string& scheme) {
  if (!user_scheme(scheme)) return scheme;
  const std::string same = same_as_of(scheme);
  if (same.empty())
    throw InputError("scheme '" + scheme + "' has no continuous form: a scheme of your own is split against the continuous form "
                     "of the built-in it claims to equal (--same-as, or same_as in its plugin table)");
  return same;
}

template <int Dim>
std::vector<DecompositionRow> decompose(const ParticleSet<Dim, Real>& input, const std::string& scheme_name,
                                        const std::string& kernel_name, const Smoothing<Real>& smoothing, const Vec<Dim, double>& lo,
                                        const Vec<Dim, double>& hi, const geometry::Interface<Dim>* interface,
                                        const FieldSpec& field, const std::vector<Index>& targets, const quadrature::Tolerance& tol,
                                        const quadrature::SmoothingField<Dim>* h_field) {
  auto particles = input;
  if (interface) particles.sides = geometry::classify_sides<Dim, Real>(particles.positions, *interface);
  const auto f_ld = polynomial_field<Dim, Real>(field);
  sample_field(particles, "f", f_ld, true);
  const auto kernel = Kernel::from_name(kernel_name);
  const std::string continuous_scheme = continuous_form_of(scheme_name);
  const Real h = smoothing.h;
  const bool variable = smoothing.per_particle;
  if (variable && smoothing.mode != HMode::gather && !h_field)
    throw InputError(std::string("the continuous form with per-particle h in ") + to_string(smoothing.mode) +
                     " mode needs h as a field of position (W(y - x, h(y)))");
  NeighborLists neighbors;
  std::vector<ParticleClass> classes;
  if (variable) {
    neighbors = find_neighbors_for<Dim, Real>(particles, kernel, smoothing, targets);
    const auto reach = support_reach<Real>(support_radii(particles, kernel), neighbors, smoothing.mode);
    classes = classify_particles<Dim, Real>(particles, neighbors, std::span<const Real>(reach));
  } else {
    neighbors = targets.empty() ? find_neighbors<Dim, Real>(particles.positions, kernel.support() * h)
                                : find_neighbors_of<Dim, Real>(particles.positions, kernel.support() * h, targets);
    classes = classify_particles(particles, neighbors, static_cast<Real>(kernel.support()) * h);
  }
  EvaluationRequest req;
  req.targets = targets;
  const auto ev = evaluate_scheme<Dim>(scheme_name, particles, neighbors, kernel, smoothing, req, default_cond_max<Real>(),
                                       "decomposition of " + field.describe());
  if (ev.outputs != make_scheme<Dim, Real>(continuous_scheme)->outputs())
    throw InputError("scheme '" + scheme_name + "' claims to equal '" + continuous_scheme + "' but has other outputs in " +
                     std::to_string(Dim) + "D");
  const quadrature::Domain<Dim> domain{lo, hi, interface};
  const auto cf = continuous_field<Dim>(field);
  std::vector<DecompositionRow> rows;
  for (std::size_t t = 0; t < ev.targets.size(); ++t) {
    const Index i = ev.targets[t];
    const Vec<Dim, double> x = particles.positions[i].template cast<double>();
    const auto hx = static_cast<double>(variable ? particles.h[i] : h);
    const auto uniform = quadrature::SmoothingField<Dim>::uniform(hx);
    const auto at = continuous_at<Dim>(continuous_scheme, kernel, variable && h_field ? *h_field : uniform, hx, domain, x, cf, tol,
                                       particles.sides[i]);
    const auto& cont = at.result;
    const std::string& failure = at.failure;
    for (std::size_t c = 0; c < ev.outputs.size(); ++c) {
      DecompositionRow r;
      r.particle = i;
      r.particle_class = classes[i];
      r.output = ev.outputs[c].name;
      r.exact = f_ld.exact(ev.outputs[c], particles.positions[i], particles.sides[i]);
      r.discrete = ev.value(t, c);
      r.status = ev.diagnostics[t].status == SolveStatus::ok ? (failure.empty() ? "ok" : failure) : to_string(ev.diagnostics[t].status);
      r.discrete_cond = static_cast<double>(ev.diagnostics[t].cond);
      r.continuous_cond = cont.cond;
      r.quadrature_fallbacks = cont.report.fallbacks;
      r.quadrature_rounding = cont.report.rounding_limited;
      if (failure.empty() && c < cont.values.size()) {
        r.continuous = cont.values[c];
        r.quadrature_error = cont.errors[c];
      } else {
        r.continuous = std::nan("");
      }
      r.smoothing = r.continuous - static_cast<double>(r.exact);
      r.discretisation = static_cast<double>(r.discrete - static_cast<Real>(r.continuous));
      r.total = static_cast<double>(r.discrete - r.exact);
      rows.push_back(r);
    }
  }
  return rows;
}

double fitted_order(const std::vector<double>& dx, const std::vector<double>& e, double floor) {
  double sx = 0, sy = 0, sxx = 0, sxy = 0;
  int n = 0;
  for (std::size_t k = 0; k < dx.size(); ++k) {
    if (!(e[k] > floor)) continue;
    const double x = std::log(dx[k]), y = std::log(e[k]);
    sx += x;
    sy += y;
    sxx += x * x;
    sxy += x * y;
    ++n;
  }
  if (n < 2) return std::nan("");
  return (n * sxy - sx * sy) / (n * sxx - sx * sx);
}

template <int Dim>
ConvergenceStudy discretisation_convergence(const std::string& scheme, const std::string& kernel, double h, double length,
                                            double ratio, int levels, const FieldSpec& field, const quadrature::Tolerance& tol) {
  ConvergenceStudy study;
  study.report = fmt::format("{} {} {}D, h = {}, domain [0, {}]^{}: |discrete - continuous| (max over outputs)\n", scheme, kernel,
                             Dim, h, length, Dim);
  study.report += fmt::format("{:>12} {:>10} {:>14} {:>14}\n", "dx", "h/dx", "interior", "boundary");
  for (int level = 0; level < levels; ++level) {
    const Real dx = static_cast<Real>(h) / (static_cast<Real>(ratio) * std::ldexp(1.0L, level));
    const int n = static_cast<int>(std::lround(static_cast<Real>(length) / dx)) + 1;
    std::array<int, Dim> counts;
    counts.fill(n);
    auto set = lattice<Dim, Real>(counts, dx, Vec<Dim, Real>::Zero());
    // The lattice discretises [-dx/2, length + dx/2]^d (its cells).
    const Vec<Dim, double> box_lo = Vec<Dim, double>::Constant(-static_cast<double>(dx) / 2);
    const Vec<Dim, double> box_hi = Vec<Dim, double>::Constant(length + static_cast<double>(dx) / 2);
    // Evaluation particles: the lattice point nearest the centre, and the one at x = 0 on the
    // centre line (a free boundary), the same points at every level.
    const auto index_of = [&](const std::array<int, Dim>& idx) {
      std::size_t k = 0, stride = 1;
      for (int a = 0; a < Dim; ++a) {
        k += static_cast<std::size_t>(idx[static_cast<std::size_t>(a)]) * stride;
        stride *= static_cast<std::size_t>(n);
      }
      return static_cast<Index>(k);
    };
    std::array<int, Dim> centre, edge;
    centre.fill((n - 1) / 2);
    edge = centre;
    edge[0] = 0;
    const auto rows = decompose<Dim>(set, scheme, kernel, h, box_lo, box_hi, nullptr, field, {index_of(centre), index_of(edge)}, tol);
    ConvergenceLevel lv;
    lv.dx = static_cast<double>(dx);
    for (const auto& r : rows) {
      const double scaled = std::fabs(r.discretisation);
      const bool inner = r.particle == index_of(centre);
      if (inner) lv.interior = std::max(lv.interior, scaled);
      else lv.boundary = std::max(lv.boundary, scaled);
      auto at = std::find(study.outputs.begin(), study.outputs.end(), r.output);
      if (at == study.outputs.end()) {
        study.outputs.push_back(r.output);
        at = study.outputs.end() - 1;
      }
      const auto o = static_cast<std::size_t>(at - study.outputs.begin());
      for (auto* v : {&lv.smoothing_interior, &lv.discretisation_interior, &lv.smoothing_boundary, &lv.discretisation_boundary})
        if (v->size() <= o) v->resize(o + 1, 0.0);
      (inner ? lv.smoothing_interior : lv.smoothing_boundary)[o] = std::fabs(r.smoothing);
      (inner ? lv.discretisation_interior : lv.discretisation_boundary)[o] = scaled;
    }
    study.levels.push_back(lv);
    study.report += fmt::format("{:>12.6g} {:>10.4g} {:>14.6g} {:>14.6g}\n", lv.dx, h / lv.dx, lv.interior, lv.boundary);
  }
  std::vector<double> dxs, ei, eb;
  for (const auto& l : study.levels) {
    dxs.push_back(l.dx);
    ei.push_back(l.interior);
    eb.push_back(l.boundary);
  }
  // Levels below 1e-11 are at the quadrature / round-off floor and left out of the fit.
  study.interior_order = fitted_order(dxs, ei, 1e-11);
  study.boundary_order = fitted_order(dxs, eb, 1e-11);
  study.report += fmt::format("fitted order (least squares, levels above 1e-11): interior {:.3g}, boundary {:.3g}\n",
                              study.interior_order, study.boundary_order);
  return study;
}

template quadrature::Field<1> continuous_field<1>(const FieldSpec&);
template quadrature::Field<2> continuous_field<2>(const FieldSpec&);
template quadrature::Field<3> continuous_field<3>(const FieldSpec&);
template ContinuousAt<1> continuous_at<1>(const std::string&, const Kernel&, const quadrature::SmoothingField<1>&, double, const quadrature::Domain<1>&, const Vec<1, double>&, const quadrature::Field<1>&, const quadrature::Tolerance&, int);
template std::optional<quadrature::SmoothingField<1>> case_smoothing_field<1>(const CaseSpec&, Real, HMode);
template quadrature::SmoothingField<1> expression_smoothing_field<1>(const std::string&, HMode, const std::string&);
template ContinuousAt<2> continuous_at<2>(const std::string&, const Kernel&, const quadrature::SmoothingField<2>&, double, const quadrature::Domain<2>&, const Vec<2, double>&, const quadrature::Field<2>&, const quadrature::Tolerance&, int);
template std::optional<quadrature::SmoothingField<2>> case_smoothing_field<2>(const CaseSpec&, Real, HMode);
template quadrature::SmoothingField<2> expression_smoothing_field<2>(const std::string&, HMode, const std::string&);
template ContinuousAt<3> continuous_at<3>(const std::string&, const Kernel&, const quadrature::SmoothingField<3>&, double, const quadrature::Domain<3>&, const Vec<3, double>&, const quadrature::Field<3>&, const quadrature::Tolerance&, int);
template std::optional<quadrature::SmoothingField<3>> case_smoothing_field<3>(const CaseSpec&, Real, HMode);
template quadrature::SmoothingField<3> expression_smoothing_field<3>(const std::string&, HMode, const std::string&);
template std::pair<Vec<1, double>, Vec<1, double>> cell_box<1>(const ParticleSet<1, Real>&);
template std::pair<Vec<2, double>, Vec<2, double>> cell_box<2>(const ParticleSet<2, Real>&);
template std::pair<Vec<3, double>, Vec<3, double>> cell_box<3>(const ParticleSet<3, Real>&);
template std::vector<DecompositionRow> decompose<1>(const ParticleSet<1, Real>&, const std::string&, const std::string&, const Smoothing<Real>&, const Vec<1, double>&, const Vec<1, double>&, const geometry::Interface<1>*, const FieldSpec&, const std::vector<Index>&, const quadrature::Tolerance&, const quadrature::SmoothingField<1>*);
template std::vector<DecompositionRow> decompose<2>(const ParticleSet<2, Real>&, const std::string&, const std::string&, const Smoothing<Real>&, const Vec<2, double>&, const Vec<2, double>&, const geometry::Interface<2>*, const FieldSpec&, const std::vector<Index>&, const quadrature::Tolerance&, const quadrature::SmoothingField<2>*);
template std::vector<DecompositionRow> decompose<3>(const ParticleSet<3, Real>&, const std::string&, const std::string&, const Smoothing<Real>&, const Vec<3, double>&, const Vec<3, double>&, const geometry::Interface<3>*, const FieldSpec&, const std::vector<Index>&, const quadrature::Tolerance&, const quadrature::SmoothingField<3>*);
template ConvergenceStudy discretisation_convergence<1>(const std::string&, const std::string&, double, double, double, int, const FieldSpec&, const quadrature::Tolerance&);
template ConvergenceStudy discretisation_convergence<2>(const std::string&, const std::string&, double, double, double, int, const FieldSpec&, const quadrature::Tolerance&);
template ConvergenceStudy discretisation_convergence<3>(const std::string&, const std::string&, double, double, double, int, const FieldSpec&, const quadrature::Tolerance&);

}  // namespace mfv::verify
