#include "run_cases.hpp"

#include "mfv/kernels/kernel.hpp"
#include "mfv/verify/cases/interfaces.hpp"
#include "mfv/verify/cases/setup.hpp"
#include "mfv/verify/checks/claims.hpp"
#include "mfv/verify/checks/decomposition.hpp"
#include "mfv/verify/checks/moments.hpp"
#include "mfv/verify/checks/reference.hpp"
#include "mfv/verify/checks/reproduction.hpp"
#include "mfv/verify/checks/same_as.hpp"
#include "mfv/verify/schemes/registry.hpp"

#include <algorithm>
#include <optional>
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
                               std::is_same_v<C, DecompositionCheck>;

/// The check types whose expectations come from the claims alone: the only ones a scheme added
/// to the suite from outside (a plugin, an external command) gets.
template <typename C>
constexpr bool from_claims = std::is_same_v<C, ReproductionCheck> || std::is_same_v<C, MomentsCheck>;

/// One (case, kernel, scheme) unit that passed selection and applicability.
template <int Dim>
struct Unit {
  const Setup<Dim>& setup;
  const Scheme<Dim, Real>& scheme;
  const Claims<Dim>& claims;
  const ExternalSpec* ext;  ///< the scheme runs as a subprocess: only its reproduction check runs
  const std::string& name;
};

template <int Dim>
std::string id_of(const char* type, const Unit<Dim>& u) {
  return unit_id(type, u.setup.spec.name, u.setup.kernel.name(), u.name);
}

template <int Dim>
void run_unit(const ReproductionCheck&, const Unit<Dim>& u, Context& ctx) {
  const auto& tol = ctx.suite.tolerances.reproduction;
  ctx.add(u.ext ? external_reproduction_check(u.setup, u.scheme, *u.ext, u.claims, tol)
                : reproduction_check(u.setup, u.scheme, u.claims, tol),
          id_of("reproduction", u));
}

template <int Dim>
void run_unit(const CanaryCheck&, const Unit<Dim>& u, Context& ctx) {
  if (u.ext) return;
  ++ctx.canary_runs[u.name];
  for (const auto& r : reproduction_check(u.setup, u.scheme, u.claims, ctx.suite.tolerances.reproduction))
    if (r.status == CheckStatus::fail) ctx.canary_failures[u.name].push_back(r.message);
}

template <int Dim>
void run_unit(const MomentsCheck& check, const Unit<Dim>& u, Context& ctx) {
  if (u.ext) return;
  ctx.add(moments_check(u.setup, u.scheme, u.claims, check.sample, ctx.suite.tolerances.moments), id_of("moments", u));
}

template <int Dim>
void run_unit(const DecompositionCheck& check, const Unit<Dim>& u, Context& ctx) {
  if (u.ext) return;
  ctx.add(decomposition_check(u.setup, u.scheme, u.claims, check), id_of("decomposition", u));
}

template <int Dim>
void run_unit(const ReferenceCheck& check, const Unit<Dim>& u, Context& ctx) {
  if (u.ext || !ctx.sel.result(id_of("reference", u))) return;
  auto entries = reference_entries(u.setup, u.scheme, check, ctx.suite.tolerances.reference);
  auto& bucket = ctx.computed_refs[check.file];
  bucket.insert(bucket.end(), entries.begin(), entries.end());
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

/// One per-case check on one (case, kernel): every scheme it names that is selected (or whose
/// same-as check is), that supports the dimension and whose kernel is smooth enough.
template <int Dim, typename C>
void run_check_on_case(const C& check, const CheckSpec& spec_of_check, CaseState<Dim>& cs, Context& ctx) {
  const auto& spec = cs.spec;
  const auto& kernel_name = cs.kernel_name;
  if (!any_glob(check.cases, spec.name) || !any_glob(check.kernels, kernel_name)) return;
  constexpr bool canary = std::is_same_v<C, CanaryCheck>;
  for (const auto& name : scheme_names(spec_of_check, ctx.suite)) {
    const SchemeSpec* sspec = find_scheme_spec(ctx.suite, name);
    // A loaded scheme that claims to equal a built-in gets a same-as check with its reproduction check.
    const std::string same =
        sspec && sspec->added && std::is_same_v<C, ReproductionCheck> ? same_as_of(name) : std::string();
    const bool same_selected = !same.empty() && ctx.sel.unit({"same-as", spec.name, kernel_name, name});
    const bool selected = ctx.sel.unit({canary ? "reproduction" : C::type, spec.name, kernel_name, name}) ||
                          (canary && ctx.sel.unit({"canary", name}));
    if (!selected && !same_selected) continue;
    if (sspec && sspec->added && !from_claims<C>) continue;
    const auto scheme = find_scheme<Dim>(name);
    if (!scheme) continue;  // a plugin scheme without this dimension
    const auto kernel = Kernel::from_name(kernel_name);
    if (scheme->kernel_order() > kernel.smoothness()) continue;  // not applicable (refused)
    if (!cs.setup) cs.setup.emplace(make_setup<Dim>(spec, cs.particles, kernel_name, cs.interface));
    const Claims<Dim> claims = claims_of<Dim>(*scheme, sspec);
    const ExternalSpec* ext = find_external(name);
    if (ext && !cs.setup->blocked.empty()) continue;  // visibility-filtered neighbours: not expressible in the protocol
    const Unit<Dim> u{*cs.setup, *scheme, claims, ext, name};
    if (same_selected)
      ctx.add(same_as_check(*cs.setup, *scheme, ext, same, ctx.suite.tolerances.same_as), id_of("same-as", u));
    if (selected) run_unit(check, u, ctx);
  }
}

template <int Dim>
void run_case(const CaseSpec& spec, Context& ctx) {
  const auto interface = spec.interface ? make_interface<Dim>(*spec.interface) : nullptr;
  const auto particles = case_particles<Dim>(spec, interface.get());
  for (const auto& kernel_name : spec.kernels) {
    CaseState<Dim> cs{spec, particles, interface.get(), kernel_name, std::nullopt};
    for (const auto& check : ctx.suite.checks)
      std::visit(
          [&](const auto& c) {
            if constexpr (runs_per_case<std::decay_t<decltype(c)>>) run_check_on_case<Dim>(c, check, cs, ctx);
          },
          check);
  }
}

}  // namespace

void run_cases(Context& ctx) {
  for (const auto& spec : ctx.suite.cases) {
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
}

std::vector<std::string> reference_files(const Suite& suite) {
  std::vector<std::string> files;
  for (const auto& spec : suite.checks)
    if (const auto* check = std::get_if<ReferenceCheck>(&spec))
      if (std::find(files.begin(), files.end(), check->file) == files.end()) files.push_back(check->file);
  return files;
}

}  // namespace mfv::verify::detail
