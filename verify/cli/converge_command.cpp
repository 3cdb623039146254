#include "commands.hpp"

#include "mfv/core/error.hpp"
#include "mfv/kernels/kernel.hpp"
#include "mfv/particles/periodic.hpp"
#include "mfv/schemes/scheme.hpp"
#include "mfv/verify/reports/convergence_report.hpp"

#include <fmt/format.h>

#include <cstdio>

namespace mfv::cli {

void register_converge(CLI::App& app, ConvergeArgs& o) {
  auto* cmd = app.add_subcommand("converge", "A refinement study of one scheme on perturbed lattices: norms, observed orders, verdict");
  cmd->footer(
      "Level l is a lattice of (count - 1) 2^l + 1 particles per axis and spacing dx / 2^l on\n"
      "[0, (count - 1) dx]^d (along a --periodic axis count 2^l particles in the box [0, count dx), the\n"
      "neighbour search wrapping), perturbed by a fraction of its own spacing (seed + l), with h following\n"
      "dx (h = support_over_dx dx / kappa) or, with --fixed-h, the h of level 0. Every particle is\n"
      "evaluated; per particle class and derivative the Linf, L1 and L2 norms (volume-weighted) of the\n"
      "error against the exact field, the pairwise and least-squares orders (L2, asymptotic range),\n"
      "and the verdict against claim + 1 - |a| (band two-sided in the interior). Prints Markdown\n"
      "tables; --out DIR also draws the plots (mfverify report). Exit 1 if an order is outside its\n"
      "band. For a suite of studies: a \"convergence\" check (docs/suites.md).\n\n"
      "Example (2D, up to 1025 x 1025 = 1,050,625 particles):\n"
      "  mfverify converge --dim 2 --scheme rsph2 --kernel cubic --count 33 --levels 6 \\\n"
      "    --field \"sin(2*x + 0.3)*cos(1.5*y) + exp(0.5*x)*y\"\n"
      "The divergence of a periodic vector field on the unit square:\n"
      "  mfverify converge --dim 2 --scheme rsph2 --kernel quintic --count 16 --levels 4 --periodic x,y \\\n"
      "    --operator divergence --component \"sin(6.283185307179586*x)\" --component \"cos(6.283185307179586*y)\"");
  cmd->add_option("--dim", o.dim, "dimension (1, 2, 3)")->required();
  cmd->add_option("--scheme", o.scheme, "scheme: a built-in, or one of --plugin or --external (its --name by default)");
  add_scheme_options(cmd, o.schemes);
  cmd->add_option("--kernel", o.kernel, "kernel")->required();
  cmd->add_option("--operator", o.op, "operator: derivatives, gradient, laplacian, divergence, curl")->capture_default_str();
  cmd->add_option("--field", o.field, "field: polynomial terms with sin/cos/exp factors");
  cmd->add_option("--component", o.component,
                  "a component of the vector field of --operator divergence or curl, in axis order (repeat: one per axis)");
  cmd->add_option("--periodic", o.periodic, "periodic axes, e.g. x,y: the box is [0, count dx) along each (dx default 1 / count)");
  cmd->add_option("--side-field", o.side_field, "S=EXPR: the field on side S (with --split-x; repeatable)");
  cmd->add_option("--split-x", o.split_x, "a planar interface x = X (sides 0 below, 1 above)");
  cmd->add_option("--count", o.count, "particles per axis at level 0")->capture_default_str();
  cmd->add_option("--dx", o.dx, "spacing at level 0 (default 1 / (count - 1))");
  cmd->add_option("--levels", o.levels, "refinement levels (2..12)")->capture_default_str();
  cmd->add_option("--perturb", o.perturb, "perturbation amplitude as a fraction of dx")->capture_default_str();
  cmd->add_option("--seed", o.seed, "perturbation seed (level l uses seed + l)")->capture_default_str();
  cmd->add_option("--support-over-dx", o.support_over_dx, "kernel support radius in spacings")->capture_default_str();
  cmd->add_flag("--fixed-h", o.fixed_h, "dx -> 0 at the h of level 0 (expected order 0)");
  cmd->add_option("--grading", o.grading, "a graded lattice: each spacing R times the previous at level 0 (R^(2^-l) at level l)")
      ->capture_default_str();
  cmd->add_option("--h-mode", o.h_mode,
                  "per-particle h following the local spacing at every level (h_j = (support_over_dx / kappa) V_j^(1/d)),\n"
                  "the pair kernel gather, scatter, mean or average (docs/mathematics.md, \"Variable smoothing length\")");
  cmd->add_option("--band", o.band, "allowed |observed - expected order|")->capture_default_str();
  cmd->add_option("--out", o.out, "also write the report (Markdown, HTML, SVG plots) to DIR");
  cmd->add_flag("--quiet", o.quiet, "no progress bar");
}

int converge_command(const ConvergeArgs& o) {
  (void)load_schemes(o.schemes);
  const std::string scheme = scheme_to_use(o.scheme, o.schemes);
  if (o.dim < 1 || o.dim > 3) throw InputError("--dim: expected 1, 2 or 3");
  if (o.count < 3) throw InputError("--count: expected at least 3 particles per axis");
  if (o.levels < 2 || o.levels > 12) throw InputError("--levels: expected 2..12");
  if (!(o.perturb >= 0 && o.perturb < 0.5)) throw InputError("--perturb: expected a fraction of dx in [0, 0.5)");
  if (!(o.support_over_dx > 0)) throw InputError("--support-over-dx: expected a positive number");
  if (!(o.band > 0)) throw InputError("--band: expected a positive width");
  (void)Kernel::from_name(o.kernel);  // InputError for an unknown kernel
  verify::Suite suite;
  suite.name = "converge";
  suite.path = "mfverify converge";
  verify::CaseSpec c;
  c.name = std::to_string(o.dim) + "d-lattice";
  c.generator = "lattice";
  c.dimension = o.dim;
  c.count.assign(static_cast<std::size_t>(o.dim), o.count);
  const Operator op = parse_operator(o.op);
  if (!o.periodic.empty()) {
    std::vector<std::string> names;
    for (std::size_t start = 0; start <= o.periodic.size();) {
      const std::size_t end = std::min(o.periodic.find(',', start), o.periodic.size());
      names.push_back(o.periodic.substr(start, end - start));
      start = end + 1;
    }
    try {
      c.periodic = periodic_axes(names, o.dim, "lattice");
    } catch (const InputError& e) {
      throw InputError(std::string("--periodic: ") + e.what() + " (expected e.g. x,y)");
    }
  }
  c.dx = !o.dx.empty() ? parse_option_number("--dx", o.dx) : c.is_periodic() ? 1.0L / o.count : 1.0L / (o.count - 1);
  if (!(c.dx > 0)) throw InputError("--dx: expected a positive spacing");
  c.perturbation = o.perturb;
  c.seed = o.seed;
  if (!(o.grading >= 1) || o.grading > 2) throw InputError("--grading: expected a spacing ratio in [1, 2]");
  if (o.grading != 1 && c.is_periodic()) throw InputError("--grading: a graded lattice is not periodic");
  c.grading = static_cast<Real>(o.grading);
  if (!o.h_mode.empty()) {
    if (o.fixed_h) throw InputError("--h-mode: not with --fixed-h (per-particle h follows the spacing at every level)");
    c.h_per_particle = true;
    c.h_mode = parse_h_mode(o.h_mode, "option --h-mode");
  }
  c.kernels = {o.kernel};
  c.h_rule = verify::CaseSpec::HRule::support_over_dx;
  c.h_value = o.support_over_dx;
  c.classes = verify::all_particle_classes();
  verify::ConvergenceCheck check;
  check.levels = o.levels;
  check.fixed_h = o.fixed_h;
  check.band = o.band;
  verify::FieldSpec field;
  if (!o.split_x.empty() && operator_components(op, o.dim) > 1)
    throw InputError(fmt::format("--operator {}: not with --split-x (the vector field has no sides)", to_string(op)));
  if (!o.split_x.empty()) {
    verify::InterfaceSpec i;
    i.type = "halfspace";
    i.normal.assign(static_cast<std::size_t>(o.dim), 0);
    i.normal[0] = 1;
    i.offset = parse_option_number("--split-x", o.split_x);
    i.source = "--split-x";
    c.interface = i;
    if (o.side_field.empty()) throw InputError("--split-x: give the field per side with --side-field 0=EXPR --side-field 1=EXPR");
    for (const auto& sf : o.side_field) {
      const auto eq = sf.find('=');
      if (eq == std::string::npos || (sf.substr(0, eq) != "0" && sf.substr(0, eq) != "1"))
        throw InputError("--side-field '" + sf + "': expected S=EXPR with S 0 or 1");
      field.by_side[std::stoi(sf.substr(0, eq))] = sf.substr(eq + 1);
    }
    if (c.is_periodic()) throw InputError("--periodic: not with --split-x (an interface is not periodic)");
  } else if (operator_components(op, o.dim) > 1) {
    if (static_cast<int>(o.component.size()) != o.dim)
      throw InputError(fmt::format("--operator {}: give the vector field with --component EXPR, one per axis ({} of them), got {}",
                                   to_string(op), o.dim, o.component.size()));
    if (!o.field.empty() || !o.side_field.empty())
      throw InputError(fmt::format("--operator {}: the field is a vector (--component), not --field", to_string(op)));
    for (const auto& text : o.component) {
      verify::FieldSpec f;
      f.everywhere = text;
      check.components.push_back(f);
    }
  } else {
    if (o.field.empty()) throw InputError("give the field with --field EXPR (or --split-x with --side-field)");
    if (!o.side_field.empty()) throw InputError("--side-field needs --split-x");
    if (!o.component.empty()) throw InputError("--component: only for --operator divergence or curl");
    field.everywhere = o.field;
  }
  check.field = field;
  check.operators = {op};
  suite.cases.push_back(c);
  verify::SchemeSpec s;
  s.name = scheme;
  suite.schemes.push_back(s);
  suite.checks.push_back(check);

  std::vector<verify::CheckResult> not_applicable;
  const auto studies = verify::convergence_studies(suite, &not_applicable);
  if (studies.empty())
    throw InputError("scheme '" + scheme + "': not applicable: " +
                     (not_applicable.empty() ? std::string("no study") : not_applicable.front().message));
  if (!o.out.empty()) {
    std::string command = fmt::format("mfverify converge --dim {} --scheme {} --kernel {} --count {} --levels {} --perturb {:g} "
                                      "--seed {} --support-over-dx {:g} --band {:g}",
                                      o.dim, scheme, o.kernel, o.count, o.levels, o.perturb, o.seed, o.support_over_dx, o.band);
    if (!o.dx.empty()) command += " --dx " + o.dx;
    if (op != Operator::derivatives) command += std::string(" --operator ") + to_string(op);
    if (!o.periodic.empty()) command += " --periodic " + o.periodic;
    for (const auto& comp : o.component) command += " --component '" + comp + "'";
    if (o.fixed_h) command += " --fixed-h";
    if (!o.field.empty()) command += " --field '" + o.field + "'";
    if (!o.split_x.empty()) command += " --split-x " + o.split_x;
    for (const auto& sf : o.side_field) command += " --side-field '" + sf + "'";
    command += " --out " + o.out + scheme_options_text(o.schemes);
    const auto summary = verify::write_convergence_report(suite, o.out, !o.quiet, command);
    std::fputs(summary.text.c_str(), stdout);
    std::printf("report: %s/index.html\n", o.out.c_str());
    return summary.all_within_band ? exit_code::ok : exit_code::check_failed;
  }
  const auto r = verify::run_study(studies.front(), o.quiet ? verify::Progress{} : verify::progress_bar());
  std::fputs(verify::study_markdown(r).c_str(), stdout);
  bool ok = true;
  for (const auto& chk : verify::convergence_checks(r)) {
    ok = ok && chk.status == verify::CheckStatus::pass;
    std::printf("%s %s\n", chk.status == verify::CheckStatus::pass ? "PASS" : "FAIL", chk.message.c_str());
  }
  return ok ? exit_code::ok : exit_code::check_failed;
}

}  // namespace mfv::cli
