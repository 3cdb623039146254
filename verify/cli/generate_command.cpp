#include "commands.hpp"

#include "mfv/particle_files/particle_file.hpp"

#include "mfv/core/error.hpp"
#include "mfv/core/format.hpp"
#include "mfv/fields/polynomial.hpp"
#include "mfv/particles/csv.hpp"
#include "mfv/geometry/classify.hpp"
#include "mfv/particles/generators.hpp"
#include "mfv/verify/cases/interfaces.hpp"
#include "mfv/verify/suite/suite.hpp"

namespace mfv::cli {

void register_generate(CLI::App& app, GenerateArgs& o) {
  auto* cmd = app.add_subcommand("generate", "Write a particle CSV: a lattice or a layout of Yan & Xu (2015), with a field and its gradient");
  cmd->footer(
      "Write a particle CSV: a lattice (optionally perturbed, with a planar side split) or one of\n"
      "the layouts of Yan & Xu (2015), with a field column and its exact gradient (the DSPH prior).\n\n"
      "Layouts:\n"
      "  seed-fig2   x = 1..20, interface x = 10.5; --m, --n move particles 11 and 12 (eq13)\n"
      "  seed-fig4   x = 1..20, side 1 for x > 10 (Tables 1, 2; default field eq30)\n"
      "  seed-fig5   x = 7..14, no interface (Table 3; eq32)\n"
      "  seed-fig6   Fig. 4 with particles 8 and 10 moved by --m, --n (Table 4; eq30)\n"
      "  seed-fig8   the 2D layout of Figs. 8-10 (eq33)\n"
      "  lattice     --dim D --count N[,N[,N]] --dx DX [--origin X,Y,Z] [--perturb A --seed S]\n"
      "              [--split-x C: side 1 where x >= C] [--grading R | --step S] [--interface FILE [--on-interface]]\n"
      "              [--h-over-spacing ETA: an h column, h_j = ETA V_j^(1/d)] [--walls L: L layers of wall particles]\n"
      "  circle      --dim 2|3 --radius R --dx DX [--origin C] [--walls L] and the lattice's other options: the\n"
      "              lattice points inside the circle (ball) are fluid, L layers around it wall particles\n"
      "              --field EXPR [--side-field S=EXPR ...]\n\n"
      "Example: mfverify generate seed-fig4 --out P.csv");
  cmd->add_option("layout", o.layout, "seed-fig2, seed-fig4, seed-fig5, seed-fig6, seed-fig8, lattice or circle")->required();
  cmd->add_option("--out", o.out,
                  "output file (written atomically; '-' for standard output): CSV, or by the name's extension VTK XML\n"
                  "(.vtu, .vtp; in double) or HDF5 (.h5, in long double; docs/formats.md)")
      ->capture_default_str();
  cmd->add_option("--h5-group", o.h5_group, "with --out P.h5: the group of the datasets")->capture_default_str();
  cmd->add_option("--function", o.function, "seed function for a seed layout: eq13, eq15, eq29, eq30, eq31, eq32, eq33");
  cmd->add_option("--m", o.m, "seed-fig2 (default 0) / seed-fig6 (required): move of the first moving particle");
  cmd->add_option("--n", o.n, "seed-fig2 (default 0) / seed-fig6 (required): move of the second moving particle");
  cmd->add_option("--dim", o.dim, "lattice: dimension 1, 2 or 3");
  cmd->add_option("--count", o.count, "lattice: particles per axis, N or N,N[,N]");
  cmd->add_option("--dx", o.dx, "lattice: spacing");
  cmd->add_option("--origin", o.origin, "lattice: position of the first particle, X[,Y[,Z]] (default 0)");
  cmd->add_option("--perturb", o.perturb, "lattice: move each coordinate uniformly in [-A, A]")->capture_default_str();
  cmd->add_option("--seed", o.seed, "lattice: seed of the perturbation (SplitMix64)")->capture_default_str();
  cmd->add_option("--split-x", o.split_x, "lattice: side 1 for particles with x >= C (before perturbation)");
  cmd->add_option("--grading", o.grading, "lattice: each spacing is R times the previous one (R >= 1)")->capture_default_str();
  cmd->add_option("--walls", o.walls,
                  "lattice, circle: layers (1-3) of wall particles (kind wall) beyond the box's faces or around the circle");
  cmd->add_option("--radius", o.radius, "circle: the radius of the disk (--dim 2) or ball (--dim 3) of fluid, centred at --origin");
  cmd->add_option("--step", o.step, "lattice: a sharp grading, the upper half along x at spacing S dx (S = 2..4)");
  cmd->add_option("--h-over-spacing", o.h_over_spacing,
                  "lattice: write an h column, each particle's own smoothing length h_j = ETA V_j^(1/d) (h proportional to\n"
                  "the local spacing; for --h per-particle)");
  cmd->add_option("--interface", o.interface, "lattice: sides from an interface file (TOML; docs/suites.md)");
  cmd->add_flag("--on-interface", o.on_interface, "lattice: add particles exactly on the interface (vertices, tips, edges)");
  cmd->add_option("--field", o.field, "lattice: polynomial on every side, e.g. '3*x^2*y - x + 1'");
  cmd->add_option("--side-field", o.side_field, "lattice: polynomial on one side, S=EXPR (repeatable)");
  cmd->add_option("--field-name", o.field_name, "name of the field column")->capture_default_str();
  cmd->add_option("--component", o.component,
                  "lattice: a further field column NAME=EXPR on every side, with its exact gradient (repeatable:\n"
                  "the components of a vector field for --operator divergence or curl, e.g. --component u='x*y'\n"
                  "--component v='y^2')");
}

namespace {

std::vector<Real> parse_list(const std::string& option, const std::string& text) {
  std::vector<Real> out;
  for (const auto& item : split_commas(text)) out.push_back(parse_option_number(option, item));
  return out;
}

template <int Dim>
ParticleSet<Dim, Real> finish_lattice(const GenerateArgs& o, ParticleSet<Dim, Real> set, Real dx);

/// The circle layout's particles: a disk (2D) or ball (3D) of --radius around --origin on a lattice
/// of --dx, with --walls layers of wall particles around it.
template <int Dim>
ParticleSet<Dim, Real> make_circle(const GenerateArgs& o, const Vec<Dim, Real>& centre) {
  if (o.radius.empty() || o.dx.empty()) throw InputError("generate circle: --radius and --dx are required");
  if (!o.count.empty() || o.grading != "1" || o.step != 1)
    throw InputError("generate circle: --count, --grading and --step apply to a lattice only");
  return ball_with_walls<Dim, Real>(parse_option_number("--radius", o.radius), parse_option_number("--dx", o.dx), o.walls, centre);
}

template <int Dim>
ParticleSet<Dim, Real> make_lattice(const GenerateArgs& o) {
  if (o.layout == "circle") {
    Vec<Dim, Real> centre = Vec<Dim, Real>::Zero();
    if (!o.origin.empty()) {
      const auto v = parse_list("--origin", o.origin);
      if (v.size() != static_cast<std::size_t>(Dim)) throw InputError("option --origin: expected " + std::to_string(Dim) + " coordinates");
      for (int a = 0; a < Dim; ++a) centre[a] = v[static_cast<std::size_t>(a)];
    }
    return finish_lattice<Dim>(o, make_circle<Dim>(o, centre), parse_option_number("--dx", o.dx));
  }
  if (o.count.empty() || o.dx.empty()) throw InputError("generate lattice: --count and --dx are required");
  const auto counts_raw = parse_list("--count", o.count);
  if (counts_raw.size() != 1 && counts_raw.size() != static_cast<std::size_t>(Dim))
    throw InputError("option --count: expected 1 or " + std::to_string(Dim) + " counts");
  std::array<int, Dim> counts{};
  for (int a = 0; a < Dim; ++a) {
    const Real c = counts_raw[counts_raw.size() == 1 ? 0 : static_cast<std::size_t>(a)];
    if (c != std::floor(c) || c < 1 || c > 1e8) throw InputError("option --count: expected positive integers");
    counts[static_cast<std::size_t>(a)] = static_cast<int>(c);
  }
  Vec<Dim, Real> origin = Vec<Dim, Real>::Zero();
  if (!o.origin.empty()) {
    const auto v = parse_list("--origin", o.origin);
    if (v.size() != static_cast<std::size_t>(Dim)) throw InputError("option --origin: expected " + std::to_string(Dim) + " coordinates");
    for (int a = 0; a < Dim; ++a) origin[a] = v[static_cast<std::size_t>(a)];
  }
  const Real dx = parse_option_number("--dx", o.dx);
  const Real grading = parse_option_number("--grading", o.grading);
  if (o.step != 1 && grading != 1) throw InputError("option --step: not with --grading (a sharp or a smooth grading, not both)");
  if (o.step != 1 && (o.step < 2 || o.step > 4)) throw InputError("option --step: expected 2, 3 or 4, got " + std::to_string(o.step));
  auto set = o.step > 1 ? stepped_lattice<Dim, Real>(counts, dx, o.step, origin) : graded_lattice<Dim, Real>(counts, dx, grading, origin);
  if (o.walls != 0) {
    if (grading != 1 || o.step != 1) throw InputError("option --walls: wall layers need a uniform lattice (no --grading or --step)");
    add_box_walls<Dim, Real>(set, counts, dx, origin, o.walls);
  }
  return finish_lattice<Dim>(o, std::move(set), dx);
}

/// What every lattice-like layout gets after its particles are placed: sides, perturbation,
/// interface, h column and fields.
template <int Dim>
ParticleSet<Dim, Real> finish_lattice(const GenerateArgs& o, ParticleSet<Dim, Real> set, Real dx) {
  if (!o.split_x.empty() && !o.interface.empty()) throw InputError("give --split-x or --interface, not both");
  if (o.on_interface && o.interface.empty()) throw InputError("--on-interface needs --interface FILE");
  if (!o.split_x.empty()) {
    const Real c = parse_option_number("--split-x", o.split_x);
    for (std::size_t j = 0; j < set.size(); ++j) set.sides[j] = set.positions[j][0] >= c ? 1 : 0;
    set.provenance.push_back("sides: 1 where x >= " + format_roundtrip(c) + ", else 0");
  }
  const Real amplitude = parse_option_number("--perturb", o.perturb);
  if (amplitude != Real(0)) perturb(set, amplitude, o.seed);
  if (!o.interface.empty()) {
    const auto iface = verify::make_interface<Dim>(verify::load_interface_file(o.interface));
    if (o.on_interface) verify::add_interface_particles<Dim>(set, *iface, dx);
    set.sides = geometry::classify_sides<Dim, Real>(set.positions, *iface);
    set.provenance.push_back("sides from the interface " + o.interface + " (" + iface->describe() + "; closed: on it is side 1)");
  }
  if (!o.h_over_spacing.empty()) {
    const Real eta = parse_option_number("--h-over-spacing", o.h_over_spacing);
    if (!(eta > 0)) throw InputError("option --h-over-spacing: expected a positive number, got '" + o.h_over_spacing + "'");
    smoothing_from_volumes(set, eta);
  }
  for (const auto& spec : o.component) {
    const auto eq = spec.find('=');
    const std::string name = eq == std::string::npos ? "" : std::string(trim(spec.substr(0, eq)));
    if (name.empty()) throw InputError("option --component: expected NAME=EXPR, got '" + spec + "'");
    if (name == o.field_name || set.find_field(name))
      throw InputError("option --component: column '" + name + "' is given twice");
    sample_field(set, name, PiecewisePolynomial<Dim, Real>(Polynomial<Dim, Real>::parse(spec.substr(eq + 1))), true);
    set.provenance.push_back("field " + name + ": " + std::string(trim(spec.substr(eq + 1))) + " (with exact gradient columns)");
  }
  if (o.field.empty() && o.side_field.empty()) {
    if (!o.component.empty()) return set;
    throw InputError("generate lattice: give the field with --field EXPR (and/or --side-field S=EXPR, --component NAME=EXPR)");
  }
  PiecewisePolynomial<Dim, Real> f = o.field.empty() ? PiecewisePolynomial<Dim, Real>()
                                                  : PiecewisePolynomial<Dim, Real>(Polynomial<Dim, Real>::parse(o.field));
  std::string description = o.field.empty() ? "" : "f = " + o.field;
  for (const auto& spec : o.side_field) {
    const auto eq = spec.find('=');
    const auto side = eq == std::string::npos ? std::nullopt : parse_integer(trim(spec.substr(0, eq)));
    if (!side) throw InputError("option --side-field: expected S=EXPR, got '" + spec + "'");
    f.on_side(static_cast<int>(*side), Polynomial<Dim, Real>::parse(spec.substr(eq + 1)));
    description += (description.empty() ? "" : "; ") + ("on side " + std::to_string(*side) + ": " + spec.substr(eq + 1));
  }
  sample_field(set, o.field_name, f, true);
  set.provenance.push_back("field " + o.field_name + ": " + description + " (with exact gradient columns)");
  return set;
}

/// Writes the set to --out: CSV, or by the name's extension VTK XML (double) or HDF5 (long double).
template <int Dim>
void write_set(const GenerateArgs& o, const ParticleSet<Dim, Real>& set) {
  if (!o.out.empty() && o.out != "-" && particle_format(o.out) != ParticleFormat::csv)
    write_particle_columns(o.out, columns_of(set), ParticleFileOptions{o.h5_group}, true);
  else
    write_output(o.out, format_particle_csv(set));
}

template <int Dim>
void seed_layout(const GenerateArgs& o, ParticleSet<Dim, Real> set, const std::string& default_eq) {
  const std::string eq = o.function.empty() ? default_eq : o.function;
  sample_field(set, o.field_name, seed_function<Dim, Real>(eq), true);
  set.provenance.push_back("field " + o.field_name + ": Yan & Xu (2015) " + eq + " (with exact gradient columns)");
  write_set(o, set);
}

}  // namespace

int generate_command(const GenerateArgs& o) {
  const auto moves = [&](bool required) {
    if (required && (o.m.empty() || o.n.empty()))
      throw InputError("generate " + o.layout + ": give the moves with --m and --n");
    return std::pair<Real, Real>(o.m.empty() ? Real(0) : parse_option_number("--m", o.m),
                           o.n.empty() ? Real(0) : parse_option_number("--n", o.n));
  };
  if (o.layout != "seed-fig2" && o.layout != "seed-fig6" && (!o.m.empty() || !o.n.empty()))
    throw InputError("options --m and --n apply to seed-fig2 and seed-fig6 only");
  if (o.layout == "seed-fig2") {
    const auto [m, n] = moves(false);
    seed_layout<1>(o, seed::fig2<Real>(m, n), "eq13");
  }
  else if (o.layout == "seed-fig4") seed_layout<1>(o, seed::fig4<Real>(), "eq30");
  else if (o.layout == "seed-fig5") seed_layout<1>(o, seed::fig5<Real>(), "eq32");
  else if (o.layout == "seed-fig6") {
    const auto [m, n] = moves(true);
    seed_layout<1>(o, seed::fig6<Real>(m, n), "eq30");
  }
  else if (o.layout == "seed-fig8") seed_layout<2>(o, seed::fig8<Real>(), "eq33");
  else if (o.layout == "lattice" || o.layout == "circle") {
    if (o.dim == 1) write_set(o, make_lattice<1>(o));
    else if (o.dim == 2) write_set(o, make_lattice<2>(o));
    else if (o.dim == 3) write_set(o, make_lattice<3>(o));
    else throw InputError("generate " + o.layout + ": --dim must be 1, 2 or 3");
  } else {
    throw InputError("unknown layout '" + o.layout + "' (known: seed-fig2, seed-fig4, seed-fig5, seed-fig6, seed-fig8, lattice, circle)");
  }
  return exit_code::ok;
}

}  // namespace mfv::cli
