// The verification runner: runs a suite's checks and collects one result per check; writes the
// suite's stored references (bless).
#pragma once

#include "mfv/core/types.hpp"
#include "mfv/verify/checks/reproduction.hpp"
#include "mfv/verify/checks/result.hpp"
#include "mfv/verify/ranks/ranks.hpp"
#include "mfv/verify/suite/suite.hpp"

#include <cstdint>
#include <functional>
#include <string>
#include <vector>

namespace mfv::verify {

/// What a skipped check means for the verdict. fail: a check that cannot run for a scheme the
/// suite itself names (one of its [[scheme]] entries, not one added from outside) fails the run;
/// warn: skipped checks are reported and counted, never failed. A check that does not apply
/// (Skip::not_applicable) never fails.
enum class SkipPolicy { fail, warn };

/// Which checks of a suite run, and whether long studies show progress.
struct RunOptions {
  std::vector<std::string> filters;  ///< glob patterns on check ids (any may match); empty: all
  std::vector<std::string> only;     ///< exact ids to run (rerun of failed checks); empty: all
  bool progress = false;             ///< a progress bar on standard error for convergence studies
  SkipPolicy skipped = SkipPolicy::fail;
  /// Keep the per-particle map of every reproduction check with a failure (RunResult::maps).
  bool particle_maps = false;
  /// Called before each case with (cases done, cases in all, the case's name): a progress line.
  std::function<void(std::size_t, std::size_t, const std::string&)> on_case;
  /// The ranks the run is spread over (null: this process alone). Collective over them: each rank
  /// runs its share of the cases and checks, every convergence study is decomposed over all of
  /// them, and every rank returns the same result, the serial run's.
  const Ranks* ranks = nullptr;
};

/// A case whose particles are drawn at random: its generator's seed, recorded in every output.
struct SeedRecord {
  std::string case_name;
  std::uint64_t seed = 0;
  Real perturbation = 0;  ///< amplitude in units of dx
};

struct RunResult {
  std::string suite_name, suite_path, tolerance_source;
  std::vector<SeedRecord> seeds;  ///< the suite's perturbed cases (SplitMix64 seeds), in suite order
  std::vector<CheckResult> checks;
  SkipPolicy skip_policy = SkipPolicy::fail;
  double seconds = 0;
  /// With RunOptions::particle_maps: per reproduction check unit (or operator pass) with a failing
  /// result, its particles' outcomes, in the order of the ids.
  std::vector<ParticleMap> maps;
  std::size_t count(CheckStatus s) const;
  /// Whether the skip policy makes this skipped check a failure of the run.
  bool fails_the_run(const CheckResult& c) const;
};

/// Runs every selected check of the suite. Bad input met while running (an unreadable particle
/// file, a missing reference) becomes a check with status error, not an exception.
RunResult run_suite(const Suite& suite, const RunOptions& options);

/// Recomputes the values of the suite's reference checks and writes them (atomically) to their
/// files; returns a human-readable diff against the previous files.
std::string bless_references(const Suite& suite, const RunOptions& options, bool dry_run);

/// Exit code for a run: 0 all pass, 1 a check failed (or a skip the policy counts as a failure),
/// 2 a check could not run (error).
int exit_code(const RunResult& r);

}  // namespace mfv::verify
