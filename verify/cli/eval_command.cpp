#include "commands.hpp"

#include "mfv/core/error.hpp"
#include "mfv/core/file.hpp"
#include "mfv/particle_files/particle_file.hpp"
#include "mfv/particles/csv.hpp"
#include "mfv/schemes/scheme.hpp"
#include "mfv/verify/evaluation/evaluation.hpp"
#include "mfv/verify/reports/eval_output.hpp"

#include <cstdio>
#include <type_traits>
#include <utility>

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
      "Under mpiexec each rank evaluates a contiguous share of the targets, the shares equal to within one\n"
      "target (every rank reads the whole file); the output is that of one rank, bit for bit (docs/mpi.md).\n\n"
      "Example: mfverify eval --particles P.csv --scheme rdsph2 --kernel cubic --h 1.5\n"
      "         mfverify eval --particles P.csv --scheme cspm --kernel quintic --h per-particle --h-mode mean\n"
      "         mfverify eval --particles P.csv --scheme morris --operator laplacian --kernel cubic --h 1.5");
  cmd->add_option("--particles", o.particles, "particle file: CSV, VTK XML (.vtu, .vtp) or HDF5 (.h5; docs/formats.md)")->required();
  cmd->add_option("--h5-group", o.h5_group, "the group of an HDF5 file's datasets (PySPH: /particles/NAME/arrays, H5Part: /Step#0)")
      ->capture_default_str();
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
  cmd->add_option("--out", o.out,
                  "write the output to FILE (atomically) instead of standard output: CSV, or by the name's extension VTK XML\n"
                  "(.vtu, .vtp: for ParaView, in double) or HDF5 (.h5, in the precision's scalar), the particles' positions and\n"
                  "the columns as point data / datasets (status 0 ok, 1 ill-conditioned, 2 singular; NaN for an empty cell)");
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

template <int Dim, typename Scalar>
int run(const EvalArgs& o, ParticleSet<Dim, Scalar> particles) {
  verify::EvalSpec spec;
  spec.source = o.particles;
  spec.scheme = scheme_name(o);
  spec.kernel = o.kernel;
  spec.h = o.h;
  spec.h_mode = o.h_mode;
  spec.op = o.op;
  spec.field = o.field;
  spec.targets = o.targets;
  spec.interface = o.interface;
  spec.override_sides = o.override_sides;
  spec.periodic = o.periodic;
  spec.fallback = o.fallback;
  spec.cond_max = o.cond_max;
  if (o.digits < 0 || o.digits > 40) throw InputError("option --digits: expected 1..40");
  const auto positions = particles.positions;
  const auto& ranks = verify::process_ranks();
  const auto ev = verify::evaluate_particles<Dim, Scalar>(spec, std::move(particles), ranks);
  if (!ranks.root()) {
    // Every rank has the whole evaluation; rank 0 alone writes (and prints: the others' standard
    // streams are closed by main).
  } else if (!o.out.empty() && particle_format(o.out) != ParticleFormat::csv) {
    write_particle_columns(o.out, verify::evaluation_columns(ev, positions), ParticleFileOptions{o.h5_group},
                           std::is_same_v<Scalar, Real>);
  } else {
    write_output(o.out, verify::format_evaluation_csv(ev, o.digits));
  }
  if (ev.n_fallback() > 0)
    std::fprintf(stderr, "mfverify: %zu of %zu particles evaluated by a lower-order fallback (%s is singular or ill-conditioned there):\n%s",
                 ev.n_fallback(), ev.targets.size(), spec.scheme.c_str(), verify::describe_fallbacks(ev, 10).c_str());
  if (ev.n_not_ok() == 0) return exit_code::ok;
  std::fprintf(stderr, "mfverify: %zu of %zu particles not evaluated (no value printed):\n%s", ev.n_not_ok(),
               ev.targets.size(), verify::describe_failures(ev, 10).c_str());
  return exit_code::numerical_failure;
}

template <typename Scalar>
int run_scalar(const EvalArgs& o) {
  return visit_particles<Scalar>(o.particles, ParticleFileOptions{o.h5_group}, [&](auto particles) { return run(o, std::move(particles)); });
}

}  // namespace

int eval_command(const EvalArgs& o) {
  (void)load_schemes(o.schemes);
  if (o.precision != "long-double" && o.precision != "double")
    throw InputError("option --precision: expected long-double or double, got '" + o.precision + "'");
  // Check names before reading a possibly large file.
  Kernel::from_name(o.kernel);
  return o.precision == "double" ? run_scalar<double>(o) : run_scalar<Real>(o);
}

}  // namespace mfv::cli
