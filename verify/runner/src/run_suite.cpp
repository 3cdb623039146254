#include "spread.hpp"

#include "mfv/core/error.hpp"
#include "mfv/verify/cases/setup.hpp"
#include "mfv/verify/checks/canary.hpp"
#include "mfv/verify/checks/conditioning.hpp"
#include "mfv/verify/checks/convergence.hpp"
#include "mfv/verify/checks/kernels.hpp"
#include "mfv/verify/checks/published.hpp"
#include "mfv/verify/checks/reference.hpp"
#include "mfv/verify/schemes/registry.hpp"
#include "mfv/verify/studies/convergence.hpp"

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <functional>

namespace mfv::verify {

std::size_t RunResult::count(CheckStatus s) const {
  return static_cast<std::size_t>(std::count_if(checks.begin(), checks.end(), [&](const CheckResult& c) { return c.status == s; }));
}

bool RunResult::fails_the_run(const CheckResult& c) const {
  return c.status == CheckStatus::skipped && skip_policy == SkipPolicy::fail && c.skip == Skip::cannot_run && c.scheme_named_by_suite;
}

int exit_code(const RunResult& r) {
  if (r.count(CheckStatus::error) > 0) return 2;
  if (r.count(CheckStatus::fail) > 0) return 1;
  return std::any_of(r.checks.begin(), r.checks.end(), [&](const CheckResult& c) { return r.fails_the_run(c); }) ? 1 : 0;
}

namespace {

using namespace detail;

/// The reference values computed per file against the stored ones.
void compare_stored_references(Context& ctx) {
  for (const auto& file : reference_files(ctx.suite)) {
    const auto it = ctx.computed_refs.find(file);
    if (it == ctx.computed_refs.end()) continue;
    const auto results = compare_references(file, it->second, [&](const std::string& uid) { return ctx.sel.result(uid); },
                                            ctx.dimension_of_case);
    ctx.result.checks.insert(ctx.result.checks.end(), results.begin(), results.end());
  }
}

void run_published(Context& ctx, const PublishedCheck& check) {
  const std::string stem = std::filesystem::path(check.file).stem().string();
  if (!ctx.sel.unit({"published", stem})) return;
  try {
    ctx.add(published_checks(check), "published/" + stem);
  } catch (const InputError& e) {
    ctx.result.checks.push_back(error_result("published/" + stem, "published", e.what()));
  }
}

void run_conditioning(Context& ctx) {
  if (ctx.sel.unit({"conditioning"})) ctx.add(conditioning_checks(ctx.suite.tolerances.conditioning), "conditioning");
}

void run_kernels(Context& ctx, const KernelsCheck& check) {
  if (ctx.sel.unit({"kernels"})) ctx.add(kernel_checks(check.kernels), "kernels");
}

/// One study of the suite's convergence checks, with the id of its unit.
struct Study {
  StudySpec spec;
  std::string uid;
  std::size_t index;  ///< 1-based, among the selected studies
  bool whole;         ///< on more than one rank: its case cannot be decomposed, it runs whole on one
};

/// The checks of one study (run_study over `ranks`), or the error of its bad input.
std::vector<CheckResult> study_checks(const Context& ctx, const Study& s, std::size_t n_studies, const Ranks& ranks) {
  if (ctx.sel.options.progress)
    std::fprintf(stderr, "study %zu/%zu: %s %s on %s (%dD, %d levels)\n", s.index, n_studies, study_label(s.spec).c_str(),
                 s.spec.kernel.c_str(), s.spec.base.name.c_str(), s.spec.base.dimension, s.spec.levels);
  return convergence_checks(run_study(s.spec, ctx.sel.options.progress ? progress_bar() : Progress{}, ranks));
}

/// A study decomposed over every rank. Bad input one rank meets (a field not periodic at its
/// images) is announced in the collective the others are in, so every rank leaves the study at
/// the same collective with the same error result; the agreement at its end makes that so for a
/// rank that fails after the study's last reduction.
std::vector<CheckResult> decomposed_study(const Context& ctx, const Study& s, std::size_t n_studies, const Ranks& ranks) {
  try {
    auto results = study_checks(ctx, s, n_studies, ranks);
    ranks.agree();
    return results;
  } catch (const InputError& e) {
    ranks.announce_failure(true, e.what());
    return {error_result(s.uid, "convergence", e.what())};
  } catch (const PeerFailure& e) {
    if (!e.input_error) throw;
    return {error_result(s.uid, "convergence", e.what())};
  }
}

/// Convergence checks: one refinement study per (case, kernel, scheme) they select, one result
/// per (class, output) of each study. A study whose lattice can be decomposed runs on every rank
/// (its levels split along the last axis); the others run whole, spread over the ranks.
void run_convergence(Context& ctx, const Ranks& ranks) {
  std::vector<StudySpec> specs;
  std::vector<CheckResult> not_applicable;
  try {
    specs = convergence_studies(ctx.suite, &not_applicable);
  } catch (const InputError& e) {
    ctx.result.checks.push_back(error_result("convergence", "convergence", e.what()));
    return;
  }
  for (auto& r : not_applicable) {
    const auto parts = split_id(r.id);  // convergence/<case>/<kernel>/<scheme>
    if (ctx.sel.unit({parts.begin(), parts.end()})) ctx.result.checks.push_back(std::move(r));
  }
  std::vector<Study> studies;
  std::vector<std::size_t> whole;  // the studies that run whole, as tasks
  for (const auto& spec : specs) {
    if (!ctx.sel.unit({"convergence", spec.base.name, spec.kernel, spec.scheme})) continue;
    const bool is_whole = ranks.size() > 1 && !why_not_decomposed(spec.base, case_dimension(spec.base)).empty();
    if (is_whole) whole.push_back(studies.size());
    studies.push_back({spec,
                       unit_id("convergence", spec.base.name, spec.kernel, spec.scheme) +
                           (spec.op == Operator::derivatives ? std::string() : std::string("/") + to_string(spec.op)),
                       studies.size() + 1, is_whole});
  }
  const auto one = [&](Context& sub, const Study& s, const Ranks& over) {
    try {
      sub.add(study_checks(sub, s, studies.size(), over), s.uid);
    } catch (const InputError& e) {
      sub.result.checks.push_back(error_result(s.uid, "convergence", e.what()));
    }
  };
  auto apart = spread(ctx, whole.size(), [&](Context& sub, std::size_t i) { one(sub, studies[whole[i]], serial_ranks()); }, ranks);
  auto next = apart.begin();  // the whole studies' contributions, in study order
  for (const auto& s : studies) {
    if (s.whole) merge(ctx, std::move(*next++));
    else if (ranks.size() == 1) one(ctx, s, ranks);
    else ctx.add(decomposed_study(ctx, s, studies.size(), ranks), s.uid);
  }
}

void finish_canary(Context& ctx, const CanaryCheck& check) {
  auto r = canary_verdict(check, ctx.canary_runs[check.canary], ctx.canary_failures[check.canary]);
  if (ctx.sel.result(r.id)) ctx.result.checks.push_back(std::move(r));
}

}  // namespace

RunResult run_suite(const Suite& suite, const RunOptions& options) {
  const auto t0 = std::chrono::steady_clock::now();
  RunResult result;
  result.suite_name = suite.name;
  result.suite_path = suite.path;
  result.tolerance_source = suite.tolerances.source;
  result.skip_policy = options.skipped;
  for (const auto& c : suite.cases)
    if (c.perturbation > 0) result.seeds.push_back({c.name, c.seed, c.perturbation});
  const Selection sel{options};
  const Ranks& ranks = options.ranks ? *options.ranks : serial_ranks();
  Context ctx{suite, sel, result, {}, {}, {}, {}, options.particle_maps};
  run_cases(ctx, ranks);
  compare_stored_references(ctx);
  // The suite's own checks, in order: published tables, kernels, conditioning (at most once).
  std::vector<std::function<void(Context&)>> checks;
  for (const auto& check : suite.checks)
    if (const auto* p = std::get_if<PublishedCheck>(&check)) checks.push_back([p](Context& sub) { run_published(sub, *p); });
  for (const auto& check : suite.checks)
    if (const auto* k = std::get_if<KernelsCheck>(&check)) checks.push_back([k](Context& sub) { run_kernels(sub, *k); });
  if (std::any_of(suite.checks.begin(), suite.checks.end(), [](const CheckSpec& c) { return std::holds_alternative<ConditioningCheck>(c); }))
    checks.push_back(run_conditioning);
  for (auto& c : spread(ctx, checks.size(), [&](Context& sub, std::size_t i) { checks[i](sub); }, ranks)) merge(ctx, std::move(c));
  run_convergence(ctx, ranks);
  for (const auto& check : suite.checks)
    if (const auto* c = std::get_if<CanaryCheck>(&check)) finish_canary(ctx, *c);
  for (auto& c : result.checks) c.user = !c.scheme.empty() && user_scheme(c.scheme);
  result.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return result;
}

}  // namespace mfv::verify
