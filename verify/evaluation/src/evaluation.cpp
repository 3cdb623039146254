#include "mfv/verify/evaluation/evaluation.hpp"

#include "mfv/core/error.hpp"
#include "mfv/core/format.hpp"
#include "mfv/geometry/classify.hpp"
#include "mfv/particles/periodic.hpp"
#include "mfv/schemes/operator.hpp"
#include "mfv/schemes/stencil.hpp"
#include "mfv/verify/cases/interfaces.hpp"
#include "mfv/verify/ranks/wire.hpp"
#include "mfv/verify/schemes/evaluate.hpp"
#include "mfv/verify/schemes/registry.hpp"
#include "mfv/verify/suite/suite.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <type_traits>

namespace mfv {

/// A particle's diagnostics between ranks (mfv/verify/ranks/wire.hpp).
template <typename A, typename Scalar>
void describe(A& a, Diagnostics<Scalar>& d) {
  a(d.n_neighbors, d.n_same_side, d.cond, d.status, d.n_unknowns, d.n_used, d.fallback);
}

}  // namespace mfv

namespace mfv::verify {

namespace {

Real option_number(const std::string& option, const std::string& text) {
  const auto v = parse_number<Real>(trim(text));
  if (!v) throw InputError("option " + option + ": expected a finite number, got '" + text + "'");
  return *v;
}

std::vector<Index> parse_targets(const std::string& text) {
  if (trim(text) == "all") return {};
  std::vector<Index> out;
  for (const auto& token : split_commas(text)) {
    const auto v = parse_integer(token);
    if (!v || *v < 0 || *v >= static_cast<long>(std::numeric_limits<Index>::max()))
      throw InputError("option --targets: expected 'all' or 0-based particle indices, got '" + token + "'");
    for (const Index seen : out)
      if (seen == static_cast<Index>(*v)) throw InputError("option --targets: particle " + token + " given twice");
    out.push_back(static_cast<Index>(*v));
  }
  return out;
}

/// The smoothing of --h and --h-mode: a number is one h for every particle (--h-mode refused),
/// "per-particle" the set's h column combined by --h-mode (gather by default). Each h must be
/// one the scalar can evaluate the kernel at: h^(Dim+3) and (kappa h)^2 normal numbers.
template <int Dim, typename Scalar>
Smoothing<Scalar> smoothing_option(const EvalSpec& o, const ParticleSet<Dim, Scalar>& particles, const Kernel& kernel) {
  const auto check_range = [&](Scalar h, auto shown) {
    // The kernel's derivatives scale like h^-(Dim+3) and the search compares (kappa h)^2: outside
    // the range where these are normal numbers of the scalar every particle would be alone or
    // every value zero (found by the bad-input corpus: h = 1e-4900 left particles without themselves).
    const Scalar r = Scalar(kernel.support()) * h, p = std::pow(h, Dim + 3);
    if (!std::isnormal(r * r) || !std::isnormal(p) || !std::isnormal(Scalar(1) / p))
      throw InputError(shown() + " is outside the range " + std::string(std::is_same_v<Scalar, double> ? "double" : "long double") +
                       " can evaluate the kernel in (h^" + std::to_string(Dim + 3) + " and (support radius)^2 must be normal numbers)");
  };
  if (o.h == "per-particle") {
    if (particles.h.empty())
      throw InputError(o.source + ": option --h per-particle: the file has no 'h' column (the smoothing length of each particle)");
    for (std::size_t j = 0; j < particles.h.size(); ++j)
      check_range(particles.h[j], [&] { return o.source + ": column 'h': h = " + format_roundtrip(particles.h[j]) + " of particle " + std::to_string(j); });
    const HMode mode = o.h_mode.empty() ? HMode::gather : parse_h_mode(o.h_mode, "option --h-mode");
    return Smoothing<Scalar>::variable(mode);
  }
  if (!o.h_mode.empty())
    throw InputError("option --h-mode: applies to --h per-particle only (--h " + o.h + " is one h for every particle)");
  const auto h = static_cast<Scalar>(option_number("--h", o.h));
  if (!(h > Scalar(0))) throw InputError("option --h: h must be positive, got '" + o.h + "'");
  check_range(h, [&] { return "option --h: h = " + o.h; });
  return Smoothing<Scalar>(h);
}

/// The largest support radius of a smoothing (the reach of periodic images).
template <int Dim, typename Scalar>
Scalar largest_radius(const Smoothing<Scalar>& h, const ParticleSet<Dim, Scalar>& particles, const Kernel& kernel) {
  if (!h.per_particle) return Scalar(kernel.support()) * h.h;
  return Scalar(kernel.support()) * *std::max_element(particles.h.begin(), particles.h.end());
}

}  // namespace

template <int Dim, typename Scalar>
Evaluation<Dim, Scalar> evaluate_particles(const EvalSpec& o, ParticleSet<Dim, Scalar> particles) {
  if (!particles.wall.empty() && particles.fluid_indices().empty())
    throw InputError(o.source + ": column 'kind': every particle is a wall particle: there is nothing to evaluate");
  const auto kernel = Kernel::from_name(o.kernel);
  const std::string& name = o.scheme;
  const bool user = user_scheme(name);
  if (user && std::is_same_v<Scalar, double>)
    throw InputError("option --precision double: scheme '" + name + "' is your own and computes in its own arithmetic "
                     "(--precision chooses the built-ins' instantiation)");
  const Operator op = parse_operator(o.op);
  const auto scheme = user ? nullptr : make_operator_scheme<Dim, Scalar>(name, op);
  const auto declared = user ? find_scheme<Dim>(name) : nullptr;  // a plugin scheme may lack this dimension
  if (user && !declared) throw InputError("scheme '" + name + "' has no " + std::to_string(Dim) + "D");
  const auto columns = operator_columns<Dim>(name, user ? declared->outputs() : scheme->outputs(), op);
  const std::vector<std::string> fields = split_commas(o.field);
  {
    const int n = operator_components(op, Dim);
    if (static_cast<int>(fields.size()) != n)
      throw InputError("option --field: the " + std::string(to_string(op)) + " in " + std::to_string(Dim) + "D takes " +
                       (n == 1 ? std::string("one field column") : std::to_string(n) + " field columns, one per component (u,v" + (n == 3 ? ",w" : "") + ")") +
                       ", got '" + o.field + "'");
  }
  const Smoothing<Scalar> h = smoothing_option(o, particles, kernel);
  Scalar cond_max = default_cond_max<Scalar>();
  if (!o.cond_max.empty()) {
    cond_max = static_cast<Scalar>(option_number("--cond-max", o.cond_max));
    if (!(cond_max >= Scalar(1))) throw InputError("option --cond-max: must be at least 1");
  }
  EvaluationRequest req;
  if (o.fallback == "lower-order") req.fallback = Fallback::lower_order;
  else if (o.fallback != "none") throw InputError("option --fallback: expected none or lower-order, got '" + o.fallback + "'");
  if (req.fallback == Fallback::lower_order) {
    if (op != Operator::derivatives)
      throw InputError("option --fallback: applies to --operator derivatives only (got --operator " + o.op + ")");
    try {
      (void)lower_order_chain<Dim, Scalar>(name);
    } catch (const InputError& e) {
      throw InputError(std::string("option --fallback: ") + e.what());
    }
  }
  for (const auto& f : fields) try {
      particles.field(f);
    } catch (const InputError& e) {
      throw InputError(o.source + ": " + e.what() + (fields.size() == 1 ? "; choose one with --field NAME" : "; name the component columns with --field u,v[,w]"));
    }
  req.targets = parse_targets(o.targets);
  if (!o.periodic.empty()) {
    // Images of the particles near a periodic face, appended; only the originals are evaluated.
    if (!o.interface.empty()) throw InputError("option --periodic: not with --interface (an interface is not periodic)");
    const auto box = parse_periodic<Dim>(o.periodic, "--periodic");
    const std::size_t n = particles.size();
    particles = with_periodic_images(particles, box, largest_radius(h, particles, kernel), o.source);
    if (req.targets.empty())
      for (std::size_t j = 0; j < n; ++j)
        if (!particles.is_wall(j)) req.targets.push_back(static_cast<Index>(j));
    for (const Index t : req.targets)
      if (static_cast<std::size_t>(t) >= n)
        throw InputError("option --targets: particle " + std::to_string(t) + " is not in " + o.source + " (" + std::to_string(n) +
                         " particles)");
  }
  // A share of the targets: a share without any evaluates the first target alone, for the
  // evaluation's columns, and drops it.
  bool drop = false;
  if (o.shares > 1) {
    if (req.targets.empty()) req.targets = particles.fluid_indices();
    check_targets(particles, req.targets);  // on every rank alike, before the shares
    const std::size_t total = req.targets.size(), first = total * o.share / o.shares, end = total * (o.share + 1) / o.shares;
    drop = first == end;
    req.targets = drop ? std::vector<Index>{req.targets.front()}
                       : std::vector<Index>(req.targets.begin() + static_cast<long>(first), req.targets.begin() + static_cast<long>(end));
  }
  // With images or a share, lists for the targets only (the others are never evaluated).
  auto neighbors = find_neighbors_for<Dim, Scalar>(particles, kernel, h,
                                                  o.periodic.empty() && o.shares == 1 ? std::span<const Index>()
                                                                                      : std::span<const Index>(req.targets));
  if (!o.interface.empty()) {
    const auto iface = make_interface<Dim>(load_interface_file(o.interface));
    const auto sides = geometry::classify_sides<Dim, Scalar>(particles.positions, *iface);
    if (particles.sides_given && !o.override_sides) {
      std::size_t bad = 0, first = 0;
      for (std::size_t j = 0; j < sides.size(); ++j)
        if (sides[j] != particles.sides[j] && bad++ == 0) first = j;
      if (bad > 0)
        throw InputError(o.source + ": the side column disagrees with " + o.interface + " at " + std::to_string(bad) +
                         " particles (first: row " + std::to_string(first) + ", side " + std::to_string(particles.sides[first]) +
                         ", the interface says " + std::to_string(sides[first]) +
                         "); drop the column or pass --override-sides");
    }
    particles.sides = sides;
    if (iface->visibility) neighbors = geometry::filter_by_visibility<Dim, Scalar>(neighbors, particles.positions, *iface);
  }
  // One evaluation per component field, combined into the operator's columns (for the default
  // operator on one field: the scheme's own evaluation, fallback columns included).
  std::vector<Evaluation<Dim, Scalar>> per;
  for (const auto& f : fields) {
    req.field = f;
    if constexpr (std::is_same_v<Scalar, Real>) {
      per.push_back(user ? evaluate_scheme<Dim>(name, particles, neighbors, kernel, h, req, cond_max, o.source)
                         : evaluate(*scheme, particles, neighbors, kernel, h, req, cond_max));
    } else {
      per.push_back(evaluate(*scheme, particles, neighbors, kernel, h, req, cond_max));
    }
  }
  auto ev = op == Operator::derivatives ? std::move(per.front()) : combine_operator(columns, per);
  if (drop) ev.targets.clear(), ev.values.clear(), ev.diagnostics.clear(), ev.primary.clear();
  return ev;
}

template <int Dim, typename Scalar>
Evaluation<Dim, Scalar> evaluate_particles(const EvalSpec& spec, ParticleSet<Dim, Scalar> particles, const Ranks& ranks) {
  if (ranks.size() == 1) return evaluate_particles<Dim, Scalar>(spec, std::move(particles));
  EvalSpec mine = spec;
  mine.share = static_cast<std::size_t>(ranks.rank());
  mine.shares = static_cast<std::size_t>(ranks.size());
  auto ev = evaluate_particles<Dim, Scalar>(mine, std::move(particles));
  WireWriter w;
  w(ev.targets, ev.values, ev.diagnostics, ev.primary);
  ev.targets.clear(), ev.values.clear(), ev.diagnostics.clear(), ev.primary.clear();
  for (const auto& theirs : ranks.all_gather(w.take())) {  // the shares in rank order: the targets in order
    std::vector<Index> targets;
    std::vector<Scalar> values;
    std::vector<Diagnostics<Scalar>> diagnostics, primary;
    WireReader r(theirs);
    r(targets, values, diagnostics, primary);
    ev.targets.insert(ev.targets.end(), targets.begin(), targets.end());
    ev.values.insert(ev.values.end(), values.begin(), values.end());
    ev.diagnostics.insert(ev.diagnostics.end(), diagnostics.begin(), diagnostics.end());
    ev.primary.insert(ev.primary.end(), primary.begin(), primary.end());
  }
  return ev;
}

template Evaluation<1, double> evaluate_particles<1, double>(const EvalSpec&, ParticleSet<1, double>, const Ranks&);
template Evaluation<2, double> evaluate_particles<2, double>(const EvalSpec&, ParticleSet<2, double>, const Ranks&);
template Evaluation<3, double> evaluate_particles<3, double>(const EvalSpec&, ParticleSet<3, double>, const Ranks&);
template Evaluation<1, Real> evaluate_particles<1, Real>(const EvalSpec&, ParticleSet<1, Real>, const Ranks&);
template Evaluation<2, Real> evaluate_particles<2, Real>(const EvalSpec&, ParticleSet<2, Real>, const Ranks&);
template Evaluation<3, Real> evaluate_particles<3, Real>(const EvalSpec&, ParticleSet<3, Real>, const Ranks&);
template Evaluation<1, double> evaluate_particles<1, double>(const EvalSpec&, ParticleSet<1, double>);
template Evaluation<2, double> evaluate_particles<2, double>(const EvalSpec&, ParticleSet<2, double>);
template Evaluation<3, double> evaluate_particles<3, double>(const EvalSpec&, ParticleSet<3, double>);
template Evaluation<1, Real> evaluate_particles<1, Real>(const EvalSpec&, ParticleSet<1, Real>);
template Evaluation<2, Real> evaluate_particles<2, Real>(const EvalSpec&, ParticleSet<2, Real>);
template Evaluation<3, Real> evaluate_particles<3, Real>(const EvalSpec&, ParticleSet<3, Real>);

}  // namespace mfv::verify
