#include "commands.hpp"

#include "mfv/core/error.hpp"
#include "mfv/core/file.hpp"
#include "mfv/kernels/kernel.hpp"
#include "mfv/particles/periodic.hpp"
#include "mfv/schemes/scheme.hpp"
#include "mfv/verify/reports/convergence_report.hpp"

#include <fmt/format.h>

#include <cstdio>

#include <sys/resource.h>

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
      "tables; --out DIR also draws the plots (mfverify report), --json FILE writes every number.\n"
      "Exit 1 if an order is outside its band and settled there; an order outside its band whose\n"
      "pairwise orders are still arriving is INCONCLUSIVE (docs/mathematics.md, \"Settled or not\").\n"
      "Under mpiexec every level is spread over the ranks, the same bits for any count (docs/mpi.md).\n"
      "For a suite of studies: a \"convergence\" check (docs/suites.md).\n\n"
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
  cmd->add_option("--json", o.json, "also write the study as JSON to FILE: every number, times only under \"seconds\"");
  cmd->add_flag("--quiet", o.quiet, "no progress bar");
}

int converge_command(const ConvergeArgs& o) {
  (void)load_schemes(o.schemes);
  const std::string scheme = scheme_to_use(o.scheme, o.schemes);
  verify::ConvergeSpec spec = o;
  spec.scheme = scheme;
  const verify::Suite suite = verify::converge_suite(spec);
  const Operator op = parse_operator(o.op);
  std::vector<verify::CheckResult> not_applicable;
  const auto studies = verify::convergence_studies(suite, &not_applicable);
  if (studies.empty())
    throw InputError("scheme '" + scheme + "': not applicable: " +
                     (not_applicable.empty() ? std::string("no study") : not_applicable.front().message));
  const auto& ranks = verify::process_ranks();
  if (!o.out.empty()) {
    if (ranks.size() > 1) throw InputError("converge --out: the report is written on one rank only; use --json FILE under mpiexec");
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
  const auto r = verify::run_study(studies.front(), o.quiet || !ranks.root() ? verify::Progress{} : verify::progress_bar(), ranks);
  std::fputs(verify::study_markdown(r).c_str(), stdout);
  bool ok = true;
  for (const auto& chk : verify::convergence_checks(r)) {
    const bool inconclusive = chk.skip == verify::Skip::inconclusive;
    ok = ok && (chk.status == verify::CheckStatus::pass || inconclusive);
    std::printf("%s %s\n", chk.status == verify::CheckStatus::pass ? "PASS" : inconclusive ? "INCONCLUSIVE" : "FAIL", chk.message.c_str());
  }
  if (!o.json.empty() && ranks.root()) write_file_atomically(o.json, verify::study_json(r, ok));
  if (!o.quiet) {
    // Measured, so on standard error with the progress: the peak resident memory of this rank.
    rusage use{};
    getrusage(RUSAGE_SELF, &use);
    const auto& finest = r.levels.back();
    std::fprintf(stderr, "memory: %.0f MiB peak on rank 0 of %d; the finest level's arrays %.0f bytes per particle (%zu particles)\n",
                 static_cast<double>(use.ru_maxrss) / 1024.0, ranks.size(),
                 static_cast<double>(finest.bytes) / static_cast<double>(finest.n_particles), finest.n_particles);
  }
  return ok ? exit_code::ok : exit_code::check_failed;
}

}  // namespace mfv::cli
