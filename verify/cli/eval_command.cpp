#include "commands.hpp"

#include "mfv/core/error.hpp"
#include "mfv/core/file.hpp"
#include "mfv/core/format.hpp"
#include "mfv/particles/csv.hpp"
#include "mfv/schemes/operator.hpp"
#include "mfv/schemes/scheme.hpp"
#include "mfv/geometry/classify.hpp"
#include "mfv/verify/reports/eval_output.hpp"
#include "mfv/verify/cases/interfaces.hpp"
#include "mfv/particles/periodic.hpp"
#include "mfv/verify/schemes/evaluate.hpp"
#include "mfv/verify/schemes/registry.hpp"
#include "mfv/verify/suite/suite.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <type_traits>

namespace mfv::cli {

void register_eval(CLI::App& app, EvalArgs& o) {
  auto* cmd = app.add_subcommand("eval", "Evaluate one scheme on a particle file: value, derivatives and diagnostics per particle");
  cmd->footer(
      "Evaluate one scheme on a particle file and print value, derivatives and diagnostics per "
      "particle.\n\n"
      "Output CSV: index (0-based input row), value and the derivative columns the scheme\n"
      "provides in canonical order (d_x, d_y, d_xx, d_xy, d_yy, ...), each printed with enough\n"
      "digits to round-trip the scalar, then n_neighbors (|N(i)|, i included), n_same_side\n"
      "(|S(i)|), cond (1-norm condition number of the scaled system; 1 when nothing is solved)\n"
      "and status (ok, ill-conditioned, singular). A particle that is not ok gets empty value\n"
      "cells and the command exits with 3.\n\n"
      "--fallback lower-order (rsph2/3, rdsph2/3 only; never the default): where the scheme is\n"
      "singular or ill-conditioned, the same family one order lower is tried, down to order 1. The\n"
      "output then has a last column 'fallback' (the scheme that gave the particle's values, empty\n"
      "for the scheme's own); such a particle's derivatives above the fallback's order are empty,\n"
      "its n_neighbors..status are the fallback's, and standard error counts and lists them. The\n"
      "exit code is 3 only if a particle is left without values.\n\n"
      "Schemes: sph, shepard, cspm, dsph (needs the prior gradient columns f_x[,f_y[,f_z]]),\n"
      "dsph-fixed, rsph1..3, rdsph1..3 (rsph/rdsph with --order K also work), and your own: a\n"
      "scheme of --plugin, or --external with its claims (--scheme defaults to its --name); these\n"
      "compute in their own arithmetic (--precision applies to the built-ins).\n"
      "Pair forms: sph-sym (conservative gradient), brookshaw, morris, fatehi-manzari (Laplacians).\n"
      "Kernels: cubic, quintic, wendland-c2, wendland-c4 (order 3 needs quintic or wendland-c4).\n\n"
      "--operator (docs/mathematics.md, \"Operators\"): derivatives (the scheme's outputs, the\n"
      "default), gradient (d_x[,d_y,d_z]), laplacian (lap: the scheme's own, e.g. brookshaw's or\n"
      "sph's sum V (f_j - f_i) lap W, else the trace of its second derivatives), divergence (div)\n"
      "and curl (2D curl; 3D curl_x,curl_y,curl_z) of a vector field given as --field u,v[,w].\n\n"
      "--h per-particle (docs/mathematics.md, \"Variable smoothing length\"): every particle its own h from the\n"
      "file's h column; --h-mode chooses how a pair's kernel combines h_i and h_j. Gradients are grad_i of the pair\n"
      "kernel with h held fixed; j is a neighbour of i where that kernel's support holds it.\n\n"
      "A 'kind' column (fluid or wall, or 0/1) marks wall particles: neighbours of the fluid, never evaluated; the\n"
      "output has the fluid rows only (docs/formats.md).\n\n"
      "Example: mfverify eval --particles P.csv --scheme rdsph2 --kernel cubic --h 1.5\n"
      "         mfverify eval --particles P.csv --scheme cspm --kernel quintic --h per-particle --h-mode mean\n"
      "         mfverify eval --particles P.csv --scheme morris --operator laplacian --kernel cubic --h 1.5");
  cmd->add_option("--particles", o.particles, "particle CSV file (docs/formats.md)")->required();
  add_scheme_options(cmd, o.schemes);
  cmd->add_option("--scheme", o.scheme, "scheme name (a built-in, or one of --plugin or --external)");
  cmd->add_option("--order", o.order, "order K for --scheme rsph or rdsph (same as rsphK)");
  cmd->add_option("--kernel", o.kernel, "kernel name")->required();
  cmd->add_option("--h", o.h,
                  "smoothing length h (> 0; the support radius is kappa h), or per-particle: each particle's own,\n"
                  "from the file's h column (a number ignores the column)")
      ->required();
  cmd->add_option("--h-mode", o.h_mode,
                  "with --h per-particle, the pair kernel: gather W(x_ij, h_i) (the default), scatter W(x_ij, h_j),\n"
                  "mean W(x_ij, (h_i + h_j)/2) or average (W(x_ij, h_i) + W(x_ij, h_j))/2");
  cmd->add_option("--field", o.field, "field column to differentiate; for divergence and curl one column per component, u,v[,w]")
      ->capture_default_str();
  cmd->add_option("--operator", o.op, "derivatives, gradient, laplacian, divergence or curl")->capture_default_str();
  cmd->add_option("--targets", o.targets, "'all' or comma-separated 0-based particle indices")->capture_default_str();
  cmd->add_option("--out", o.out, "write the CSV to FILE (atomically) instead of standard output");
  cmd->add_option("--precision", o.precision, "scalar type: long-double (reference) or double")
      ->capture_default_str();
  cmd->add_option("--digits", o.digits, "significant digits of the values (default: shortest round-trip)");
  cmd->add_option("--interface", o.interface,
                  "interface file (TOML: type = halfspace | sphere | polygon | crack | mesh; docs/suites.md): the\n"
                  "sides come from it (checked against a 'side' column if the file has one) and, for a\n"
                  "crack (or visibility = true), neighbours it blocks are removed");
  cmd->add_flag("--override-sides", o.override_sides, "with --interface: replace the file's side column instead of checking it");
  cmd->add_option("--periodic", o.periodic,
                  "periodic axes and their box, AXIS=LO:HI,... (e.g. x=0:1,y=0:1): the particles must lie in [LO, HI);\n"
                  "the neighbour search wraps (images of the particles near a face; periodic fields)");
  cmd->add_option("--cond-max", o.cond_max,
                  "condition-number threshold above which a particle is ill-conditioned "
                  "(default 1/sqrt(eps): 3.0e9 in long double, 6.7e7 in double)");
  cmd->add_option("--fallback", o.fallback,
                  "none, or lower-order: where the scheme is singular or ill-conditioned, use the same family one\n"
                  "order lower (counted in the 'fallback' column and on standard error)")
      ->capture_default_str();
}

namespace {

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

std::string scheme_name(const EvalArgs& o) {
  if (o.order == 0) return scheme_to_use(o.scheme, o.schemes);
  const std::string k = std::to_string(o.order);
  for (const std::string family : {"rsph", "rdsph"}) {
    if (o.scheme == family) return family + k;
    if (o.scheme == family + k) return o.scheme;
  }
  throw InputError("option --order " + k + " does not apply to scheme '" + o.scheme +
                   "' (use it with rsph or rdsph)");
}

/// The smoothing of --h and --h-mode: a number is one h for every particle (--h-mode refused),
/// "per-particle" the file's h column combined by --h-mode (gather by default). Each h must be
/// one the scalar can evaluate the kernel at: h^(Dim+3) and (kappa h)^2 normal numbers.
template <int Dim, typename Scalar>
Smoothing<Scalar> smoothing_option(const EvalArgs& o, const ParticleSet<Dim, Scalar>& particles, const Kernel& kernel) {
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
      throw InputError(o.particles + ": option --h per-particle: the file has no 'h' column (the smoothing length of each particle)");
    for (std::size_t j = 0; j < particles.h.size(); ++j)
      check_range(particles.h[j], [&] { return o.particles + ": column 'h': h = " + format_roundtrip(particles.h[j]) + " of particle " + std::to_string(j); });
    const HMode mode = o.h_mode.empty() ? HMode::gather : parse_h_mode(o.h_mode, "option --h-mode");
    return Smoothing<Scalar>::variable(mode);
  }
  if (!o.h_mode.empty())
    throw InputError("option --h-mode: applies to --h per-particle only (--h " + o.h + " is one h for every particle)");
  const auto h = static_cast<Scalar>(parse_option_number("--h", o.h));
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

template <int Dim, typename Scalar>
int run(const EvalArgs& o, const std::string& text) {
  auto particles = parse_particle_csv<Dim, Scalar>(text, o.particles);
  if (!particles.wall.empty() && particles.fluid_indices().empty())
    throw InputError(o.particles + ": column 'kind': every particle is a wall particle: there is nothing to evaluate");
  const auto kernel = Kernel::from_name(o.kernel);
  const std::string name = scheme_name(o);
  const bool user = verify::user_scheme(name);
  if (user && std::is_same_v<Scalar, double>)
    throw InputError("option --precision double: scheme '" + name + "' is your own and computes in its own arithmetic "
                     "(--precision chooses the built-ins' instantiation)");
  const Operator op = parse_operator(o.op);
  const auto scheme = user ? nullptr : make_operator_scheme<Dim, Scalar>(name, op);
  const auto declared = user ? verify::find_scheme<Dim>(name) : nullptr;  // a plugin scheme may lack this dimension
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
    cond_max = static_cast<Scalar>(parse_option_number("--cond-max", o.cond_max));
    if (!(cond_max >= Scalar(1))) throw InputError("option --cond-max: must be at least 1");
  }
  if (o.digits < 0 || o.digits > 40) throw InputError("option --digits: expected 1..40");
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
      throw InputError(o.particles + ": " + e.what() + (fields.size() == 1 ? "; choose one with --field NAME" : "; name the component columns with --field u,v[,w]"));
    }
  req.targets = parse_targets(o.targets);
  if (!o.periodic.empty()) {
    // Images of the particles near a periodic face, appended; only the originals are evaluated.
    if (!o.interface.empty()) throw InputError("option --periodic: not with --interface (an interface is not periodic)");
    const auto box = parse_periodic<Dim>(o.periodic, "--periodic");
    const std::size_t n = particles.size();
    particles = with_periodic_images(particles, box, largest_radius(h, particles, kernel), o.particles);
    if (req.targets.empty())
      for (std::size_t j = 0; j < n; ++j)
        if (!particles.is_wall(j)) req.targets.push_back(static_cast<Index>(j));
    for (const Index t : req.targets)
      if (static_cast<std::size_t>(t) >= n)
        throw InputError("option --targets: particle " + std::to_string(t) + " is not in " + o.particles + " (" + std::to_string(n) +
                         " particles)");
  }
  // With images, lists for the originals only (the images are never evaluated).
  auto neighbors = find_neighbors_for<Dim, Scalar>(particles, kernel, h,
                                                  o.periodic.empty() ? std::span<const Index>() : std::span<const Index>(req.targets));
  if (!o.interface.empty()) {
    const auto iface = verify::make_interface<Dim>(verify::load_interface_file(o.interface));
    const auto sides = geometry::classify_sides<Dim, Scalar>(particles.positions, *iface);
    if (particles.sides_given && !o.override_sides) {
      std::size_t bad = 0, first = 0;
      for (std::size_t j = 0; j < sides.size(); ++j)
        if (sides[j] != particles.sides[j] && bad++ == 0) first = j;
      if (bad > 0)
        throw InputError(o.particles + ": the side column disagrees with " + o.interface + " at " + std::to_string(bad) +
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
      per.push_back(user ? verify::evaluate_scheme<Dim>(name, particles, neighbors, kernel, h, req, cond_max, o.particles)
                         : evaluate(*scheme, particles, neighbors, kernel, h, req, cond_max));
    } else {
      per.push_back(evaluate(*scheme, particles, neighbors, kernel, h, req, cond_max));
    }
  }
  const Evaluation<Dim, Scalar> ev = op == Operator::derivatives ? std::move(per.front()) : combine_operator(columns, per);
  write_output(o.out, verify::format_evaluation_csv(ev, o.digits));
  if (ev.n_fallback() > 0)
    std::fprintf(stderr, "mfverify: %zu of %zu particles evaluated by a lower-order fallback (%s is singular or ill-conditioned there):\n%s",
                 ev.n_fallback(), ev.targets.size(), name.c_str(), verify::describe_fallbacks(ev, 10).c_str());
  if (ev.n_not_ok() == 0) return exit_code::ok;
  std::fprintf(stderr, "mfverify: %zu of %zu particles not evaluated (no value printed):\n%s", ev.n_not_ok(),
               ev.targets.size(), verify::describe_failures(ev, 10).c_str());
  return exit_code::numerical_failure;
}

template <typename Scalar>
int run_scalar(const EvalArgs& o, const std::string& text) {
  switch (particle_csv_dimension(text, o.particles)) {
    case 1: return run<1, Scalar>(o, text);
    case 2: return run<2, Scalar>(o, text);
    default: return run<3, Scalar>(o, text);
  }
}

}  // namespace

int eval_command(const EvalArgs& o) {
  (void)load_schemes(o.schemes);
  if (o.precision != "long-double" && o.precision != "double")
    throw InputError("option --precision: expected long-double or double, got '" + o.precision + "'");
  // Check names before reading a possibly large file.
  Kernel::from_name(o.kernel);
  const std::string text = read_file(o.particles);
  return o.precision == "double" ? run_scalar<double>(o, text) : run_scalar<Real>(o, text);
}

}  // namespace mfv::cli
