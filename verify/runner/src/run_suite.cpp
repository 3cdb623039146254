#include "run_cases.hpp"

#include "mfv/core/error.hpp"
#include "mfv/verify/checks/canary.hpp"
#include "mfv/verify/checks/conditioning.hpp"
#include "mfv/verify/checks/convergence.hpp"
#include "mfv/verify/checks/kernels.hpp"
#include "mfv/verify/checks/published.hpp"
#include "mfv/verify/checks/reference.hpp"
#include "mfv/verify/schemes/registry.hpp"

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <filesystem>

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

/// Convergence checks: one refinement study per (case, kernel, scheme) they select, one result
/// per (class, output) of each study.
void run_convergence(Context& ctx) {
  std::vector<StudySpec> studies;
  std::vector<CheckResult> not_applicable;
  try {
    studies = convergence_studies(ctx.suite, &not_applicable);
  } catch (const InputError& e) {
    ctx.result.checks.push_back(error_result("convergence", "convergence", e.what()));
    return;
  }
  for (auto& r : not_applicable) {
    const auto parts = split_id(r.id);  // convergence/<case>/<kernel>/<scheme>
    if (ctx.sel.unit({parts.begin(), parts.end()})) ctx.result.checks.push_back(std::move(r));
  }
  std::size_t index = 0;
  for (const auto& spec : studies) {
    ++index;
    if (!ctx.sel.unit({"convergence", spec.base.name, spec.kernel, spec.scheme})) continue;
    const std::string uid = unit_id("convergence", spec.base.name, spec.kernel, spec.scheme) +
                            (spec.op == Operator::derivatives ? std::string() : std::string("/") + to_string(spec.op));
    try {
      if (ctx.sel.options.progress)
        std::fprintf(stderr, "study %zu/%zu: %s %s on %s (%dD, %d levels)\n", index, studies.size(), study_label(spec).c_str(),
                     spec.kernel.c_str(), spec.base.name.c_str(), spec.base.dimension, spec.levels);
      const auto r = run_study(spec, ctx.sel.options.progress ? progress_bar() : Progress{});
      ctx.add(convergence_checks(r), uid);
    } catch (const InputError& e) {
      ctx.result.checks.push_back(error_result(uid, "convergence", e.what()));
    }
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
  Context ctx{suite, sel, result, {}, {}, {}, {}, options.particle_maps};
  run_cases(ctx);
  compare_stored_references(ctx);
  for (const auto& check : suite.checks)
    if (const auto* p = std::get_if<PublishedCheck>(&check)) run_published(ctx, *p);
  for (const auto& check : suite.checks)
    if (const auto* k = std::get_if<KernelsCheck>(&check)) run_kernels(ctx, *k);
  if (std::any_of(suite.checks.begin(), suite.checks.end(), [](const CheckSpec& c) { return std::holds_alternative<ConditioningCheck>(c); }))
    run_conditioning(ctx);
  run_convergence(ctx);
  for (const auto& check : suite.checks)
    if (const auto* c = std::get_if<CanaryCheck>(&check)) finish_canary(ctx, *c);
  for (auto& c : result.checks) c.user = !c.scheme.empty() && user_scheme(c.scheme);
  result.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return result;
}

}  // namespace mfv::verify
