#include "commands.hpp"

#include "mfv/particle_files/particle_file.hpp"

#include "mfv/core/error.hpp"
#include "mfv/core/file.hpp"
#include "mfv/core/format.hpp"
#include "mfv/fields/polynomial.hpp"
#include "mfv/particles/csv.hpp"
#include "mfv/kernels/kernel.hpp"
#include "mfv/schemes/operator.hpp"
#include "mfv/verify/schemes/registry.hpp"
#include "mfv/verify/studies/decomposition.hpp"
#include "mfv/verify/cases/interfaces.hpp"
#include "mfv/verify/suite/suite.hpp"

#include <fmt/format.h>

#include <cstdio>
#include <map>

namespace mfv::cli {

void register_continuous(CLI::App& app, ContinuousArgs& o) {
  auto* cmd = app.add_subcommand("continuous", "Split a scheme's error into smoothing and discretisation errors (GSL quadrature)");
  cmd->footer(
      "At every target particle: the exact value of the field, the discrete scheme, and its continuous\n"
      "form (the same formula with sums replaced by integrals over the support within the domain box,\n"
      "by adaptive quadrature): smoothing error = continuous - exact, discretisation error =\n"
      "discrete - continuous, total = discrete - exact. Prints the largest of each per particle class;\n"
      "--out writes every (particle, output) as CSV. The field is analytic: --function EXPR (a\n"
      "polynomial in x, y, z) or --side-function S=EXPR per side; the particle file's columns are not used\n"
      "for it. The domain box defaults to the particles' cells (bounding box widened by half the mean\n"
      "spacing).\n\n"
      "With --convergence (no particle file): lattices of spacing h/ratio, h/(2 ratio), ... filling\n"
      "[0, length]^dim at fixed h; prints |discrete - continuous| at an interior particle and at one on\n"
      "the free boundary x = 0, with the fitted orders.\n\n"
      "Per-particle h: --h per-particle takes the file's h column (h_i at each particle) and --h-mode the pair\n"
      "kernel (docs/mathematics.md, \"Variable smoothing length\"). Outside gather mode the continuous form also\n"
      "needs h between the particles, W(y - x, h(y)): give it as a field of position with --h-field EXPR (then\n"
      "every particle's h is EXPR at the particle, and the file's h column is not read).");
  cmd->add_option("--particles", o.particles, "particle file: CSV, VTK XML (.vtu, .vtp) or HDF5 (.h5; docs/formats.md)");
  cmd->add_option("--h5-group", o.h5_group, "the group of an HDF5 file's datasets (PySPH: /particles/NAME/arrays, H5Part: /Step#0)")
      ->capture_default_str();
  cmd->add_option("--scheme", o.scheme,
                  "scheme: a built-in, or one of --plugin or --external (split against the continuous form of the built-in "
                  "it claims to equal)");
  add_scheme_options(cmd, o.schemes);
  cmd->add_option("--kernel", o.kernel, "kernel name")->required();
  cmd->add_option("--h", o.h, "smoothing length: a number, or per-particle")->required();
  cmd->add_option("--h-mode", o.h_mode, "with --h per-particle: the pair kernel, gather (default), scatter, mean or average");
  cmd->add_option("--h-field", o.h_field, "with --h per-particle: h as a field of position, e.g. '0.1 + 0.02*x'");
  cmd->add_option("--operator", o.op, "operator: derivatives, gradient, laplacian, divergence, curl")->capture_default_str();
  cmd->add_option("--function", o.function, "the field: a polynomial on every side, e.g. '1 + x*y'");
  cmd->add_option("--component", o.component,
                  "a component of the vector field of --operator divergence or curl, in axis order (repeat: one per axis)");
  cmd->add_option("--side-function", o.side_function, "the field on one side: S=EXPR (repeatable)");
  cmd->add_option("--interface", o.interface, "interface file (sides of particles and of the integration region)");
  cmd->add_option("--domain", o.domain, "domain box 'x0,y0,...:x1,y1,...' (default: the particles' cells)");
  cmd->add_option("--targets", o.targets, "'all' or comma-separated particle indices")->capture_default_str();
  cmd->add_option("--tolerance", o.tolerance, "relative tolerance of the quadrature")->capture_default_str();
  cmd->add_option("--out", o.out, "write every (particle, output) as CSV to FILE");
  cmd->add_flag("--convergence", o.convergence, "run the dx -> 0 study instead (no particle file)");
  cmd->add_option("--dim", o.dim, "--convergence: dimension");
  cmd->add_option("--length", o.length, "--convergence: domain edge length")->capture_default_str();
  cmd->add_option("--ratio", o.ratio, "--convergence: h/dx of the first level")->capture_default_str();
  cmd->add_option("--levels", o.levels, "--convergence: number of levels (dx halves each time)")->capture_default_str();
}

namespace {

verify::FieldSpec field_of(const ContinuousArgs& o) {
  verify::FieldSpec f;
  f.everywhere = o.function;
  for (const auto& spec : o.side_function) {
    const auto eq = spec.find('=');
    const auto side = eq == std::string::npos ? std::nullopt : parse_integer(trim(spec.substr(0, eq)));
    if (!side) throw InputError("option --side-function: expected S=EXPR, got '" + spec + "'");
    f.by_side[static_cast<int>(*side)] = spec.substr(eq + 1);
  }
  if (f.everywhere.empty() && f.by_side.empty()) throw InputError("give the field with --function EXPR or --side-function S=EXPR");
  if (!f.everywhere.empty() && !f.by_side.empty()) throw InputError("give --function or --side-function, not both");
  return f;
}

/// The smoothing of --h, --h-mode and --h-field, and h as a field for the continuous form (with
/// --h-field; the particles then take its values as their h).
template <int Dim>
std::pair<Smoothing<Real>, std::optional<quadrature::SmoothingField<Dim>>> continuous_smoothing(const ContinuousArgs& o,
                                                                                               ParticleSet<Dim, Real>& particles) {
  if (o.h != "per-particle") {
    if (!o.h_mode.empty() || !o.h_field.empty())
      throw InputError(std::string("option ") + (o.h_mode.empty() ? "--h-field" : "--h-mode") + ": applies to --h per-particle only (--h " +
                       o.h + " is one h for every particle)");
    const Real h = parse_option_number("--h", o.h);
    return {Smoothing<Real>(h), std::nullopt};
  }
  const HMode mode = o.h_mode.empty() ? HMode::gather : parse_h_mode(o.h_mode, "option --h-mode");
  std::optional<quadrature::SmoothingField<Dim>> field;
  if (!o.h_field.empty()) {
    field = verify::expression_smoothing_field<Dim>(o.h_field, mode, "option --h-field");
    const auto p = Polynomial<Dim, Real>::parse(o.h_field);
    particles.h.resize(particles.size());
    for (std::size_t j = 0; j < particles.size(); ++j) {
      particles.h[j] = p.value(particles.positions[j]);
      if (!(particles.h[j] > 0) || !std::isfinite(particles.h[j]))
        throw InputError("option --h-field: h = " + format_roundtrip(particles.h[j]) + " at particle " + std::to_string(j) +
                         ", not a positive finite number");
    }
  } else if (mode != HMode::gather) {
    throw InputError(std::string("option --h-mode ") + to_string(mode) + ": the continuous form needs h between the particles as well, " +
                     "W(y - x, h(y)): give h as a field of position with --h-field EXPR");
  } else if (particles.h.empty()) {
    throw InputError(o.particles + ": option --h per-particle: the file has no 'h' column (the smoothing length of each particle)");
  }
  std::vector<Real> sorted = particles.h;
  std::sort(sorted.begin(), sorted.end());
  return {Smoothing<Real>::variable(mode, sorted[sorted.size() / 2]), field};
}

template <int Dim>
int run_decomposition(const ContinuousArgs& o, ParticleSet<Dim, Real> particles) {
  auto [lo, hi] = verify::cell_box<Dim>(particles);
  if (!o.domain.empty()) {
    const auto colon = o.domain.find(':');
    const auto a = colon == std::string::npos ? std::vector<std::string>{} : split_commas(o.domain.substr(0, colon));
    const auto b = colon == std::string::npos ? std::vector<std::string>{} : split_commas(o.domain.substr(colon + 1));
    if (a.size() != static_cast<std::size_t>(Dim) || b.size() != static_cast<std::size_t>(Dim))
      throw InputError("option --domain: expected " + std::to_string(Dim) + " coordinates on each side of ':'");
    for (int c = 0; c < Dim; ++c) {
      lo[c] = static_cast<double>(parse_option_number("--domain", a[static_cast<std::size_t>(c)]));
      hi[c] = static_cast<double>(parse_option_number("--domain", b[static_cast<std::size_t>(c)]));
      if (!(lo[c] < hi[c])) throw InputError("option --domain: empty box");
    }
  }
  std::unique_ptr<geometry::Interface<Dim>> iface;
  if (!o.interface.empty()) iface = verify::make_interface<Dim>(verify::load_interface_file(o.interface));
  std::vector<Index> targets;
  if (trim(o.targets) != "all")
    for (const auto& t : split_commas(o.targets)) {
      const auto v = parse_integer(t);
      if (!v || *v < 0 || *v >= static_cast<long>(particles.size()))
        throw InputError("option --targets: expected particle indices below " + std::to_string(particles.size()) + ", got '" + t + "'");
      targets.push_back(static_cast<Index>(*v));
    }
  const double rel = static_cast<double>(parse_option_number("--tolerance", o.tolerance));
  const auto [smoothing, h_field] = continuous_smoothing<Dim>(o, particles);
  const auto* field_h = h_field ? &*h_field : nullptr;
  const Operator op = parse_operator(o.op);
  std::vector<verify::DecompositionRow> rows;
  if (op == Operator::derivatives) {
    rows = verify::decompose<Dim>(particles, o.scheme, o.kernel, smoothing, lo, hi, iface.get(), field_of(o), targets, {rel, 1e-12},
                                  field_h);
  } else {
    // The operator's columns from the decomposition of each component (the continuous form of a
    // column is the same combination of the continuous outputs).
    if (separate_operator_scheme(o.scheme, op))
      throw InputError(fmt::format("option --operator: the {} of {} is a scheme of its own, not a combination of {}'s outputs; "
                                   "its continuous form is not offered here",
                                   to_string(op), o.scheme, o.scheme));
    const auto scheme = verify::find_scheme<Dim>(o.scheme);
    if (!scheme) throw InputError("scheme '" + o.scheme + "' has no " + std::to_string(Dim) + "D");
    std::vector<OperatorColumn> columns;
    try {
      columns = operator_columns<Dim>(o.scheme, scheme->outputs(), op);
    } catch (const UnsupportedError& e) {
      throw InputError(e.what());
    }
    std::vector<verify::FieldSpec> fields;
    if (operator_components(op, Dim) == 1) {
      if (!o.component.empty()) throw InputError("option --component: only for --operator divergence or curl");
      fields.push_back(field_of(o));
    } else {
      if (!o.function.empty() || !o.side_function.empty())
        throw InputError(fmt::format("--operator {}: the field is a vector (--component), not --function", to_string(op)));
      if (static_cast<int>(o.component.size()) != Dim)
        throw InputError(fmt::format("--operator {}: give the vector field with --component EXPR, one per axis ({} of them), got {}",
                                     to_string(op), Dim, o.component.size()));
      for (const auto& expr : o.component) {
        verify::FieldSpec f;
        f.everywhere = expr;
        fields.push_back(f);
      }
    }
    std::vector<std::vector<verify::DecompositionRow>> per_component;
    for (const auto& f : fields)
      per_component.push_back(
          verify::decompose<Dim>(particles, o.scheme, o.kernel, smoothing, lo, hi, iface.get(), f, targets, {rel, 1e-12}, field_h));
    std::vector<std::string> outputs;
    for (const auto& a : scheme->outputs()) outputs.push_back(a.name);
    rows = verify::combine_decomposition(columns, outputs, per_component);
  }
  // Per class: the largest errors over particles and outputs.
  struct Worst {
    double smoothing = 0, discretisation = 0, total = 0, quadrature = 0;
    std::size_t rows = 0, failed = 0;
  };
  std::map<std::string, Worst> by_class;
  std::string csv =
      "index,class,output,exact,discrete,continuous,smoothing,discretisation,total,quadrature_error,quadrature_fallbacks,"
      "quadrature_rounding,discrete_cond,continuous_cond,status\n";
  std::size_t failed = 0;
  // A value that could not be computed (a singular or ill-conditioned system, a failed
  // quadrature) is an empty cell, never a number (docs/design.md, "Contracts"); the status says why.
  const auto cell = [](auto v, int digits) {
    if (!std::isfinite(static_cast<Real>(v))) return std::string();
    return digits == 0 ? format_roundtrip(v) : format_significant(v, digits);
  };
  for (const auto& r : rows) {
    auto& w = by_class[verify::to_string(r.particle_class)];
    ++w.rows;
    csv += fmt::format("{},{},{},{},{},{},{},{},{},{},{},{},{},{},{}\n", r.particle, verify::to_string(r.particle_class), r.output,
                       cell(r.exact, 0), cell(r.discrete, 0), cell(r.continuous, 0), cell(r.smoothing, 6),
                       cell(r.discretisation, 6), cell(r.total, 6), cell(r.quadrature_error, 3), r.quadrature_fallbacks,
                       r.quadrature_rounding, format_significant(r.discrete_cond, 6), format_significant(r.continuous_cond, 6), r.status);
    if (r.status != "ok") {
      ++w.failed;
      ++failed;
      continue;
    }
    w.smoothing = std::max(w.smoothing, std::fabs(r.smoothing));
    w.discretisation = std::max(w.discretisation, std::fabs(r.discretisation));
    w.total = std::max(w.total, std::fabs(r.total));
    w.quadrature = std::max(w.quadrature, r.quadrature_error);
  }
  std::string table = fmt::format("{}{} {} h = {} on {} ({} particle outputs), domain box [{}] .. [{}]\n", o.scheme,
                                  op == Operator::derivatives ? std::string() : std::string(" ") + to_string(op), o.kernel,
                                  !smoothing.per_particle ? o.h
                                  : o.h_field.empty()     ? fmt::format("per-particle ({})", to_string(smoothing.mode))
                                                          : fmt::format("per-particle ({}, the field {})", to_string(smoothing.mode), o.h_field),
                                  o.particles, rows.size(), fmt::join(std::vector<double>(lo.data(), lo.data() + Dim), ", "),
                                  fmt::join(std::vector<double>(hi.data(), hi.data() + Dim), ", "));
  table += fmt::format("{:<20} {:>8} {:>14} {:>14} {:>14} {:>12} {:>8}\n", "class", "outputs", "max|smoothing|",
                       "max|discret.|", "max|total|", "quad. error", "failed");
  for (const auto& [cls, w] : by_class)
    table += fmt::format("{:<20} {:>8} {:>14.4g} {:>14.4g} {:>14.4g} {:>12.2g} {:>8}\n", cls, w.rows, w.smoothing, w.discretisation,
                         w.total, w.quadrature, w.failed);
  std::fputs(table.c_str(), stdout);
  if (!o.out.empty()) write_output(o.out, csv);
  if (failed > 0) {
    std::fprintf(stderr, "mfverify: %zu particle outputs could not be decomposed (see the status column)\n", failed);
    return exit_code::numerical_failure;
  }
  return exit_code::ok;
}

}  // namespace

int continuous_command(const ContinuousArgs& args) {
  (void)load_schemes(args.schemes);
  ContinuousArgs o = args;
  o.scheme = scheme_to_use(args.scheme, args.schemes);
  (void)verify::continuous_form_of(o.scheme);  // InputError for a scheme of one's own that claims no built-in
  Kernel::from_name(o.kernel);
  if (o.convergence) {
    if (!o.particles.empty()) throw InputError("--convergence builds its own lattices: drop --particles");
    if (!o.h_mode.empty() || !o.h_field.empty()) throw InputError("--convergence keeps one h for every particle: drop --h-mode and --h-field");
    const double h = static_cast<double>(parse_option_number("--h", o.h));
    const double rel = static_cast<double>(parse_option_number("--tolerance", o.tolerance));
    if (o.levels < 2 || o.levels > 10) throw InputError("option --levels: expected 2..10");
    if (!(o.ratio >= 1) || !(o.length > 4 * h)) throw InputError("--convergence: need ratio >= 1 and length > 4 h");
    verify::ConvergenceStudy study;
    const auto f = field_of(o);
    switch (o.dim) {
      case 1: study = verify::discretisation_convergence<1>(o.scheme, o.kernel, h, o.length, o.ratio, o.levels, f, {rel, 1e-14}); break;
      case 2: study = verify::discretisation_convergence<2>(o.scheme, o.kernel, h, o.length, o.ratio, o.levels, f, {rel, 1e-14}); break;
      case 3: study = verify::discretisation_convergence<3>(o.scheme, o.kernel, h, o.length, o.ratio, o.levels, f, {rel, 1e-14}); break;
      default: throw InputError("--convergence: --dim must be 1, 2 or 3");
    }
    std::fputs(study.report.c_str(), stdout);
    return exit_code::ok;
  }
  if (o.particles.empty()) throw InputError("give --particles FILE (or --convergence)");
  return visit_particles<Real>(o.particles, ParticleFileOptions{o.h5_group},
                               [&](auto particles) { return run_decomposition(o, std::move(particles)); });
}

}  // namespace mfv::cli
