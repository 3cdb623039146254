#include "run_cases.hpp"

#include "mfv/core/error.hpp"
#include "mfv/kernels/kernel.hpp"
#include "mfv/schemes/stencil.hpp"
#include "mfv/verify/cases/interfaces.hpp"
#include "mfv/verify/cases/setup.hpp"
#include "mfv/verify/checks/claims.hpp"
#include "mfv/verify/checks/conservation.hpp"
#include "mfv/verify/checks/decomposition.hpp"
#include "mfv/verify/checks/moments.hpp"
#include "mfv/verify/checks/neighbors.hpp"
#include "mfv/verify/checks/precision.hpp"
#include "mfv/verify/checks/reference.hpp"
#include "mfv/verify/checks/reproduction.hpp"
#include "mfv/verify/checks/sides.hpp"
#include "mfv/verify/checks/same_as.hpp"
#include "mfv/verify/schemes/registry.hpp"
#include "mfv/verify/studies/decomposition.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <optional>
#include <set>
#include <type_traits>

namespace mfv::verify::detail {

void Context::add(const std::vector<CheckResult>& results, const std::string& unit) {
  for (const auto& r : results)
    if (r.id == unit || sel.result(r.id)) result.checks.push_back(r);
}

namespace {

/// The check types that run per (case, kernel, scheme); the others run once per suite.
template <typename C>
constexpr bool runs_per_case = std::is_same_v<C, ReproductionCheck> || std::is_same_v<C, MomentsCheck> ||
                               std::is_same_v<C, ReferenceCheck> || std::is_same_v<C, CanaryCheck> ||
                               std::is_same_v<C, DecompositionCheck> || std::is_same_v<C, PrecisionCheck> ||
                               std::is_same_v<C, ConservationCheck> || std::is_same_v<C, AdjointCheck>;

/// One (case, kernel, scheme) unit that passed selection and applicability.
template <int Dim>
struct Unit {
  const Setup<Dim>& setup;
  const Scheme<Dim, Real>& scheme;
  const Claims<Dim>& claims;
  const ExternalSpec* ext;  ///< the scheme runs as a subprocess
  const geometry::Interface<Dim>* interface;  ///< the case's, or null
  const std::string& name;
  bool added;               ///< added to the suite from outside (not one of its [[scheme]] entries)
};

template <int Dim>
std::string id_of(const char* type, const Unit<Dim>& u) {
  return unit_id(type, u.setup.spec.name, u.setup.kernel.name(), u.name);
}

/// Records that a check of the unit did not run, and why.
template <int Dim>
void skip(const char* type, const Unit<Dim>& u, Skip why, const std::string& reason, Context& ctx) {
  auto r = skipped_result(id_of(type, u), type, why, reason);
  r.case_name = u.setup.spec.name;
  r.kernel = u.setup.kernel.name();
  r.scheme = u.name;
  r.dimension = Dim;
  r.scheme_named_by_suite = !u.added;
  ctx.result.checks.push_back(std::move(r));
}

/// Why a scheme has no columns for op, in words that do not depend on the scheme (the skipped
/// results of many schemes share it; each names its scheme).
std::string not_offered(Operator op, int dim) {
  if (op == Operator::curl && dim == 1) return "the curl needs two or three dimensions";
  return fmt::format("the scheme does not offer the {}: it needs {}", to_string(op), operator_needs(op));
}

/// The first claim of a [[scheme]] entry on one of the columns, if any.
std::optional<std::pair<std::string, int>> claim_on_columns(const SchemeSpec* spec, const std::vector<std::string>& columns) {
  if (spec)
    for (const auto& [name, degree] : spec->claims)
      if (std::find(columns.begin(), columns.end(), name) != columns.end()) return std::pair(name, degree);
  return std::nullopt;
}

/// A check result of the unit skipped as not applicable under its own id.
template <int Dim>
CheckResult not_applicable_result(const std::string& id, const Unit<Dim>& u, const std::string& why) {
  auto r = skipped_result(id, "reproduction", Skip::not_applicable, why);
  r.case_name = u.setup.spec.name;
  r.kernel = u.setup.kernel.name();
  r.scheme = u.name;
  r.dimension = Dim;
  r.scheme_named_by_suite = !u.added;
  return r;
}

/// The reproduction check of a unit for the check's operators. Each operator's columns come from
/// the scheme that computes it (a built-in's operator scheme, e.g. sph's own Laplacian, else the
/// unit's own scheme); the columns of one scheme are judged in one pass over its weights (the
/// derivatives' columns are its outputs). A column already judged under an earlier operator is not
/// judged again (brookshaw's lap is its derivatives' output and the laplacian). An operator the
/// scheme does not offer is skipped as not applicable, unless the [[scheme]] entry claims one of
/// its columns: then that claim is an error.
template <int Dim>
void run_unit(const ReproductionCheck& check, const Unit<Dim>& u, Context& ctx) {
  const auto& tol = ctx.suite.tolerances.reproduction;
  // The map of a pass, kept when one of its selected results failed (run --vtk).
  const auto keep = [&](ParticleMap& map, const std::vector<CheckResult>& results, const std::string& id) {
    if (!ctx.particle_maps ||
        std::none_of(results.begin(), results.end(), [&](const CheckResult& r) { return r.status == CheckStatus::fail && ctx.sel.result(r.id); }))
      return;
    map.id = id;
    ctx.result.maps.push_back(std::move(map));
  };
  if (check.operators == std::vector<Operator>{Operator::derivatives}) {
    ParticleMap map;
    ParticleMap* want = ctx.particle_maps ? &map : nullptr;
    const auto r = u.ext ? external_reproduction_check(u.setup, u.scheme, *u.ext, u.claims, tol, nullptr, want)
                         : reproduction_check(u.setup, u.scheme, u.claims, tol, nullptr, want);
    ctx.add(r, id_of("reproduction", u));
    keep(map, r, id_of("reproduction", u));
    return;
  }
  struct Pass {
    std::unique_ptr<Scheme<Dim, Real>> own;  ///< null: the unit's scheme
    std::vector<OperatorColumn> columns;
  };
  std::vector<Pass> passes(1);
  std::vector<CheckResult> out;
  std::set<std::string> judged;  // the columns judged so far
  const SchemeSpec* spec = find_scheme_spec(ctx.suite, u.name);
  for (const Operator op : check.operators) {
    const std::string id = id_of("reproduction", u) + "/" + to_string(op);
    auto own = separate_operator_scheme<Dim>(u.name, op);
    const Scheme<Dim, Real>& scheme = own ? *own : u.scheme;
    std::vector<OperatorColumn> columns;
    try {
      columns = operator_columns<Dim>(u.name, scheme.outputs(), op);
    } catch (const UnsupportedError& e) {
      const auto claim = claim_on_columns(spec, operator_column_names<Dim>(op));
      out.push_back(claim ? error_result(id, "reproduction",
                                         fmt::format("scheme '{}' claims {} = {}, but {}", u.name, claim->first, claim->second, e.what()))
                          : not_applicable_result(id, u, not_offered(op, Dim)));
      continue;
    }
    std::erase_if(columns, [&](const OperatorColumn& q) { return judged.count(q.name) > 0; });
    if (columns.empty()) continue;
    if (scheme.kernel_order() > u.setup.kernel.smoothness()) {
      out.push_back(not_applicable_result(id, u,
                                          fmt::format("the {} of {} needs a kernel with {} continuous derivatives; {} has {}", to_string(op),
                                                      u.name, scheme.kernel_order(), u.setup.kernel.name(), u.setup.kernel.smoothness())));
      continue;
    }
    for (const auto& q : columns) judged.insert(q.name);
    if (own) {
      passes.push_back({std::move(own), std::move(columns)});
    } else {
      auto& c = passes.front().columns;
      c.insert(c.end(), columns.begin(), columns.end());
    }
  }
  for (const auto& pass : passes) {
    if (pass.columns.empty()) continue;
    const Scheme<Dim, Real>& scheme = pass.own ? *pass.own : u.scheme;
    const auto claims = column_claims<Dim>(pass.columns, scheme, spec);
    ParticleMap map;
    ParticleMap* want = ctx.particle_maps ? &map : nullptr;
    const auto r = u.ext ? external_reproduction_check(u.setup, scheme, *u.ext, claims, tol, &pass.columns, want)
                         : reproduction_check(u.setup, scheme, claims, tol, &pass.columns, want);
    keep(map, r, id_of("reproduction", u) + (pass.own ? "/" + scheme.name() : std::string()));
    out.insert(out.end(), r.begin(), r.end());
  }
  ctx.add(out, id_of("reproduction", u));
}

template <int Dim>
void run_unit(const CanaryCheck&, const Unit<Dim>& u, Context& ctx) {
  ++ctx.canary_runs[u.name];
  auto results = reproduction_check(u.setup, u.scheme, u.claims, ctx.suite.tolerances.reproduction);
  // A canary that claims conservation (a broken pair form) is judged on it too.
  if (u.scheme.conservative() && pair_kernel_symmetric(u))
    results.push_back(conservation_check(u.setup, u.scheme, u.name, true, ctx.suite.tolerances.conservation));
  if (const auto partner = u.scheme.adjoint_divergence(); !partner.empty() && pair_kernel_symmetric(u))
    if (const auto divergence = find_scheme<Dim>(partner))
      results.push_back(adjoint_check(u.setup, u.scheme, u.name, *divergence, partner, true, ctx.suite.tolerances.conservation));
  for (const auto& r : results)
    if (r.status == CheckStatus::fail) ctx.canary_failures[u.name].push_back(r.message);
}

/// Whether a conservation or summation-by-parts claim can hold on the unit's case: the pair
/// kernel must be symmetric (grad_i W_ij = -grad_j W_ji, j in N(i) iff i in N(j)), so not with
/// per-particle h in gather or scatter mode (docs/mathematics.md, "Variable smoothing length").
template <int Dim>
bool pair_kernel_symmetric(const Unit<Dim>& u) {
  return !u.setup.smoothing.per_particle || symmetric(u.setup.smoothing.mode);
}

/// Why sums over the particles do not apply with wall particles.
constexpr const char* kWalls =
    "wall particles are neighbours but never evaluated: the sums over the fluid particles leave the pairs with the walls "
    "(the force on the walls) unbalanced";

/// Why the continuous forms do not apply with wall particles.
constexpr const char* kWallsContinuous =
    "the continuous forms integrate over the case's bounding box, which with wall particles is not the fluid's domain";

/// A check formed from the weights at every particle, which a scheme of the protocol does not give.
template <int Dim>
void skip_weights_check(const char* type, const Unit<Dim>& u, Context& ctx) {
  skip(type, u, Skip::cannot_run,
       u.ext->in_process ? "an in-process scheme gives values, not the weights at every particle this check is formed from (probing "
                           "them would take a call per particle); plugins and C++ schemes get it"
                         : "a subprocess scheme gives values, not the weights this check is formed from; plugins and C++ schemes get it",
       ctx);
}

/// The conservation of the unit's gradient: claimed by the scheme or its [[scheme]] entry.
template <int Dim>
void run_unit(const ConservationCheck&, const Unit<Dim>& u, Context& ctx) {
  if (u.ext) return skip_weights_check("conservation", u, ctx);
  if (!u.setup.particles.wall.empty()) return skip("conservation", u, Skip::not_applicable, kWalls, ctx);
  const SchemeSpec* spec = find_scheme_spec(ctx.suite, u.name);
  const bool claimed = (spec && spec->conservative ? *spec->conservative : u.scheme.conservative()) && pair_kernel_symmetric(u);
  try {
    ctx.add({conservation_check(u.setup, u.scheme, u.name, claimed, ctx.suite.tolerances.conservation)}, id_of("conservation", u));
  } catch (const UnsupportedError&) {
    skip("conservation", u, Skip::not_applicable, not_offered(Operator::gradient, Dim), ctx);
  }
}

/// Summation by parts between the unit's gradient and a divergence: the check's, else the one the
/// scheme (or its [[scheme]] entry) claims, else its own. Claimed when that is the claimed one.
template <int Dim>
void run_unit(const AdjointCheck& check, const Unit<Dim>& u, Context& ctx) {
  if (u.ext) return skip_weights_check("adjoint", u, ctx);
  if (!u.setup.particles.wall.empty()) return skip("adjoint", u, Skip::not_applicable, kWalls, ctx);
  const SchemeSpec* spec = find_scheme_spec(ctx.suite, u.name);
  const std::string partner = spec && spec->adjoint ? *spec->adjoint : u.scheme.adjoint_divergence();
  const std::string name = !check.divergence.empty() ? check.divergence : !partner.empty() ? partner : u.name;
  const auto other = name == u.name ? nullptr : find_scheme<Dim>(name);
  if (name != u.name && !other)
    return skip("adjoint", u, Skip::not_applicable, fmt::format("the divergence's scheme {} has no {}D", name, Dim), ctx);
  try {
    ctx.add({adjoint_check(u.setup, u.scheme, u.name, other ? *other : u.scheme, name,
                           !partner.empty() && partner == name && pair_kernel_symmetric(u),
                           ctx.suite.tolerances.conservation)},
            id_of("adjoint", u));
  } catch (const UnsupportedError&) {
    skip("adjoint", u, Skip::not_applicable,
         name == u.name ? not_offered(Operator::gradient, Dim) : "the divergence's scheme " + name + " has no first derivatives", ctx);
  }
}

template <int Dim>
void run_unit(const MomentsCheck& check, const Unit<Dim>& u, Context& ctx) {
  if (u.ext && u.ext->in_process) {
    ctx.add(in_process_moments_check(u.setup, u.scheme, *u.ext, u.claims, check.sample, ctx.suite.tolerances.moments),
            id_of("moments", u));
    return;
  }
  if (u.ext)
    return skip("moments", u, Skip::cannot_run,
                "a subprocess scheme's weights would take one call per neighbour of every sampled particle; plugins, C++ and "
                "in-process schemes get this check (docs/external.md)",
                ctx);
  ctx.add(moments_check(u.setup, u.scheme, u.claims, check.sample, ctx.suite.tolerances.moments), id_of("moments", u));
}

/// Why the continuous forms do not apply to a periodic case.
constexpr const char* kNotPeriodic =
    "the continuous forms (by quadrature) integrate over the case's bounding box, which a periodic case does not bound";

/// Why the continuous forms cannot run with per-particle h other than gather on some cases.
constexpr const char* kNoHField =
    "the case's per-particle h is known at its particles only (not a lattice case): the continuous forms in scatter, mean "
    "and average modes integrate W(y - x, h(y)) and need h as a field of position";

/// Whether a unit's continuous forms need a field of h that its case does not have.
template <int Dim>
bool lacks_h_field(const Unit<Dim>& u) {
  const auto& s = u.setup.smoothing;
  return s.per_particle && s.mode != HMode::gather && !case_smoothing_field<Dim>(u.setup.spec, u.setup.h, s.mode);
}

template <int Dim>
void run_unit(const DecompositionCheck& check, const Unit<Dim>& u, Context& ctx) {
  if (u.setup.spec.is_periodic()) return skip("decomposition", u, Skip::not_applicable, kNotPeriodic, ctx);
  if (!u.setup.particles.wall.empty()) return skip("decomposition", u, Skip::not_applicable, kWallsContinuous, ctx);
  if (lacks_h_field(u)) return skip("decomposition", u, Skip::cannot_run, kNoHField, ctx);
  if (user_scheme(u.name) && same_as_of(u.name).empty())
    return skip("decomposition", u, Skip::cannot_run,
                "the continuous form (by quadrature) is the built-ins': a scheme of your own is split against the built-in it "
                "claims to equal, and this one claims none",
                ctx);
  ctx.add(decomposition_check(u.setup, u.scheme, u.claims, check), id_of("decomposition", u));
}

/// The first component of a check's ids: its type, or for a reference check of continuous forms
/// "reference-continuous" (their stored values are apart from the discrete ones).
template <typename C>
const char* type_of(const C& check) {
  if constexpr (std::is_same_v<C, ReferenceCheck>) return check.continuous ? "reference-continuous" : C::type;
  else if constexpr (std::is_same_v<C, CanaryCheck>) return "reproduction";
  else return C::type;
}

template <int Dim>
void run_unit(const ReferenceCheck& check, const Unit<Dim>& u, Context& ctx) {
  const char* type = type_of(check);
  if (!ctx.sel.result(id_of(type, u))) return;
  if (u.added)
    return skip(type, u, Skip::cannot_run,
                "the suite's stored references hold no values of a scheme added from outside: name it in a suite of your own "
                "and bless that suite's references (docs/tutorial.md)",
                ctx);
  if (check.continuous && user_scheme(u.name) && same_as_of(u.name).empty())
    return skip(type, u, Skip::cannot_run,
                "the continuous forms (by quadrature) are the built-ins': a scheme of your own has the continuous form of the "
                "built-in it claims to equal, and this one claims none",
                ctx);
  if (check.continuous && u.setup.spec.is_periodic()) return skip(type, u, Skip::not_applicable, kNotPeriodic, ctx);
  if (check.continuous && !u.setup.particles.wall.empty()) return skip(type, u, Skip::not_applicable, kWallsContinuous, ctx);
  if (check.continuous && lacks_h_field(u)) return skip(type, u, Skip::cannot_run, kNoHField, ctx);
  const auto& tol = ctx.suite.tolerances.reference;
  auto entries = check.continuous ? continuous_reference_entries(u.setup, u.scheme, u.interface, check, tol)
                 : u.ext          ? external_reference_entries(u.setup, u.scheme, *u.ext, check, tol)
                                  : reference_entries(u.setup, u.scheme, check, tol);
  auto& bucket = ctx.computed_refs[check.file];
  bucket.insert(bucket.end(), entries.begin(), entries.end());
}

template <int Dim>
void run_unit(const PrecisionCheck& check, const Unit<Dim>& u, Context& ctx) {
  if (user_scheme(u.name))
    return skip("precision", u, Skip::not_applicable,
                "a scheme of your own computes in its own arithmetic; its same-as check compares it with the long double "
                "built-in it claims to equal",
                ctx);
  ctx.add(precision_check(u.setup, u.scheme, u.interface, check.sample, ctx.suite.tolerances.precision), id_of("precision", u));
}

/// The schemes a check runs on: its canary, or the suite's schemes its globs select.
std::vector<std::string> scheme_names(const CheckSpec& check, const Suite& suite) {
  if (const auto* canary = std::get_if<CanaryCheck>(&check)) return {canary->canary};
  std::vector<std::string> names;
  for (const auto& sc : suite.schemes)
    if (any_glob(check_scope(check).schemes, sc.name)) names.push_back(sc.name);
  return names;
}

/// The particles of a case, its interface and, per kernel, its set-up when a check needs it.
template <int Dim>
struct CaseState {
  const CaseSpec& spec;
  const ParticleSet<Dim, Real>& particles;
  const geometry::Interface<Dim>* interface;
  const std::string& kernel_name;
  std::optional<Setup<Dim>> setup;
};

/// A check that does not apply to a scheme, before its set-up is built.
void skip_unit(const char* type, const CaseSpec& spec, const std::string& kernel, const std::string& scheme, int dim, bool added,
               const std::string& reason, Context& ctx) {
  auto r = skipped_result(unit_id(type, spec.name, kernel, scheme), type, Skip::not_applicable, reason);
  r.case_name = spec.name;
  r.kernel = kernel;
  r.scheme = scheme;
  r.dimension = dim;
  r.scheme_named_by_suite = !added;
  ctx.result.checks.push_back(std::move(r));
}

/// One per-case check on one (case, kernel): every scheme it names that is selected (or whose
/// same-as check is). A scheme without the case's dimension, or that needs a smoother kernel,
/// gets the check skipped as not applicable; what cannot run for a kind of scheme is skipped
/// with its reason by run_unit.
template <int Dim, typename C>
void run_check_on_case(const C& check, const CheckSpec& spec_of_check, CaseState<Dim>& cs, Context& ctx) {
  const auto& spec = cs.spec;
  const auto& kernel_name = cs.kernel_name;
  if (!any_glob(check.cases, spec.name) || !any_glob(check.kernels, kernel_name)) return;
  constexpr bool canary = std::is_same_v<C, CanaryCheck>;
  const char* type = type_of(check);
  for (const auto& name : scheme_names(spec_of_check, ctx.suite)) {
    const SchemeSpec* sspec = find_scheme_spec(ctx.suite, name);
    const bool added = sspec && sspec->added;
    // A user's scheme that claims to equal a built-in gets a same-as check with its reproduction check.
    const std::string same = user_scheme(name) && std::is_same_v<C, ReproductionCheck> ? same_as_of(name) : std::string();
    const bool same_selected = !same.empty() && ctx.sel.unit({"same-as", spec.name, kernel_name, name});
    const bool selected = ctx.sel.unit({type, spec.name, kernel_name, name}) || (canary && ctx.sel.unit({"canary", name}));
    if (!selected && !same_selected) continue;
    const auto scheme = find_scheme<Dim>(name);
    if (!scheme) {
      if (selected) skip_unit(type, spec, kernel_name, name, Dim, added, fmt::format("{} has no {}D", name, Dim), ctx);
      continue;
    }
    const auto kernel = Kernel::from_name(kernel_name);
    if (scheme->kernel_order() > kernel.smoothness()) {
      if (selected)
        skip_unit(type, spec, kernel_name, name, Dim, added,
                  fmt::format("{} needs a kernel with {} continuous derivatives; {} has {}", name, scheme->kernel_order(), kernel_name,
                              kernel.smoothness()),
                  ctx);
      continue;
    }
    if (!cs.setup) cs.setup.emplace(make_setup<Dim>(spec, cs.particles, kernel_name, cs.interface));
    const Claims<Dim> claims = claims_of<Dim>(*scheme, sspec);
    const ExternalSpec* ext = find_external(name);
    const Unit<Dim> u{*cs.setup, *scheme, claims, ext, cs.interface, name, added};
    if (ext && !cs.setup->blocked.empty()) {  // visibility-filtered neighbours: not expressible in the protocol
      const std::string why = "the case's neighbour lists are filtered by visibility (a crack), which the subprocess protocol "
                              "cannot pass on";
      if (selected) skip(type, u, Skip::cannot_run, why, ctx);
      if (same_selected) skip("same-as", u, Skip::cannot_run, why, ctx);
      continue;
    }
    if (same_selected)
      ctx.add(same_as_check(*cs.setup, *scheme, ext, same, ctx.suite.tolerances.same_as), id_of("same-as", u));
    if (selected) run_unit(check, u, ctx);
  }
}

/// The neighbour self-check of one (case, kernel): no scheme involved.
template <int Dim>
void run_neighbors(const NeighborsCheck& check, const CaseState<Dim>& cs, Context& ctx) {
  if (!any_glob(check.cases, cs.spec.name) || !any_glob(check.kernels, cs.kernel_name)) return;
  if (!ctx.sel.unit({"neighbors", cs.spec.name, cs.kernel_name})) return;
  const auto kernel = Kernel::from_name(cs.kernel_name);
  const Real radius = Real(kernel.support()) * cs.spec.h_for(kernel.support());
  std::optional<std::vector<Real>> radii;
  if (cs.spec.h_per_particle) {
    // The h the case's set-up gives (make_setup): the lattice's local spacing, or the file's column.
    auto p = cs.particles;
    give_case_smoothing_lengths(cs.spec, p, cs.spec.h_for(kernel.support()));
    radii = support_radii(p, kernel);
  }
  ctx.add(neighbors_check<Dim>(cs.spec.name, cs.kernel_name, cs.particles, radius, radii ? &*radii : nullptr, cs.spec.h_mode),
          "neighbors/" + cs.spec.name + "/" + cs.kernel_name);
}

template <int Dim>
void run_case(const CaseSpec& spec, Context& ctx) {
  const auto interface = spec.interface ? make_interface<Dim>(*spec.interface) : nullptr;
  const auto particles = case_particles<Dim>(spec, interface.get());
  for (const auto& check : ctx.suite.checks)
    if (const auto* sides = std::get_if<SidesCheck>(&check))
      if (any_glob(sides->cases, spec.name) && ctx.sel.unit({"sides", spec.name})) {
        try {
          ctx.add({sides_check<Dim>(spec, interface.get(), particles, sides->ties)}, "sides/" + spec.name);
        } catch (const InputError& e) {
          ctx.result.checks.push_back(error_result("sides/" + spec.name, "sides", e.what()));
        }
      }
  for (const auto& kernel_name : spec.kernels) {
    CaseState<Dim> cs{spec, particles, interface.get(), kernel_name, std::nullopt};
    for (const auto& check : ctx.suite.checks)
      std::visit(
          [&](const auto& c) {
            using C = std::decay_t<decltype(c)>;
            if constexpr (runs_per_case<C>) run_check_on_case<Dim>(c, check, cs, ctx);
            if constexpr (std::is_same_v<C, NeighborsCheck>) run_neighbors<Dim>(c, cs, ctx);
          },
          check);
  }
}

}  // namespace

void run_case(Context& ctx, std::size_t index) {
  const auto& spec = ctx.suite.cases[index];
  if (ctx.sel.options.on_case) ctx.sel.options.on_case(index, ctx.suite.cases.size(), spec.name);
  try {
    const int dim = case_dimension(spec);
    ctx.dimension_of_case[spec.name] = dim;
    switch (dim) {
      case 1: run_case<1>(spec, ctx); break;
      case 2: run_case<2>(spec, ctx); break;
      default: run_case<3>(spec, ctx); break;
    }
  } catch (const std::exception& e) {
    ctx.result.checks.push_back(error_result("case/" + spec.name, "case", e.what()));
  }
}

std::vector<std::string> reference_files(const Suite& suite) {
  std::vector<std::string> files;
  for (const auto& spec : suite.checks)
    if (const auto* check = std::get_if<ReferenceCheck>(&spec))
      if (std::find(files.begin(), files.end(), check->file) == files.end()) files.push_back(check->file);
  return files;
}

}  // namespace mfv::verify::detail
