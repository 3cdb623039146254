// Internal to the runner: tasks of a run spread over the ranks, and what each task added to the
// run brought back to every rank in task order, so that the merged run is the serial one.
#pragma once

#include "run_cases.hpp"

#include "mfv/verify/ranks/ranks.hpp"

#include <functional>
#include <map>
#include <string>
#include <vector>

namespace mfv::verify::detail {

/// What one task added to a Context.
struct Contribution {
  std::vector<CheckResult> checks;
  std::vector<ParticleMap> maps;
  std::map<std::string, std::vector<ReferenceEntry>> computed_refs;
  std::map<std::string, int> canary_runs;
  std::map<std::string, std::vector<std::string>> canary_failures;
  std::map<std::string, int> dimension_of_case;
};

/// Collective: runs tasks 0..n-1, task i on rank i mod P, each into a Context of its own (the
/// suite, selection and options of ctx); returns every task's contribution on every rank, in task
/// order. On one rank the tasks run in order and nothing is copied.
std::vector<Contribution> spread(const Context& ctx, std::size_t n, const std::function<void(Context&, std::size_t)>& task,
                                 const Ranks& ranks);

/// Appends a contribution to ctx as if its task had run on ctx itself.
void merge(Context& ctx, Contribution&& c);

/// Collective: every case of the suite (run_case), spread over the ranks, merged in suite order.
void run_cases(Context& ctx, const Ranks& ranks);

/// A contribution as bytes and back (exposed for the round-trip test).
std::string to_bytes(const Contribution& c);
Contribution contribution_from_bytes(std::string_view bytes);

}  // namespace mfv::verify::detail
