#include "commands.hpp"

#include "mfv/core/error.hpp"
#include "mfv/verify/reports/results.hpp"
#include "mfv/verify/runner/random_configs.hpp"
#include "mfv/verify/runner/runner.hpp"
#include "mfv/verify/schemes/registry.hpp"

#include <fmt/format.h>

#include <cstdio>
#include <map>

namespace mfv::cli {

void register_random(CLI::App& app, RandomArgs& o) {
  auto* random = app.add_subcommand("random", "No false alarms: reproduction and moment checks on seeded random configurations");
  random->footer(
      "Draws --count configurations from SplitMix64(--seed): dimension 1-3, lattice size, spacing\n"
      "10^U(-2,0), perturbation 0-0.3 dx, grading 1-1.05, one of the four kernels, support 3-4 times the\n"
      "largest spacing (4.2-5 in 1D), and a half-space or sphere interface in about two cases of three\n"
      "(docs/suites.md). Runs the reproduction and moment\n"
      "checks of every built-in scheme (or --scheme, or the schemes of --plugin and --external) with the default\n"
      "tolerances; a correct scheme must pass them all. Prints the failures with their configuration.\n"
      "Exit 0 when every check passes, 1 otherwise.");
  random->add_option("--count", o.count, "number of configurations")->capture_default_str();
  random->add_option("--seed", o.seed, "seed of the configuration generator")->capture_default_str();
  random->add_option("--scheme", o.scheme_names, "scheme to check (repeatable; default: every built-in)");
  add_scheme_options(random, o.schemes);
  random->add_flag("--progress", o.progress, "print a line per 100 configurations on standard error");
  random->add_option("--case", o.only_case, "run only configuration K (0-based) of the draw and print its full summary");
}

int random_command(const RandomArgs& o) {
  std::vector<std::string> schemes = o.scheme_names;
  for (const auto& name : load_schemes(o.schemes)) schemes.push_back(name);
  if (o.count == 0) throw InputError("--count must be at least 1");
  const auto base = verify::load_suite(data_path("verify/suites/default.toml"));
  auto suite = verify::random_suite(o.count, o.seed, schemes, base.tolerances);
  if (o.only_case >= 0) {
    if (static_cast<std::size_t>(o.only_case) >= suite.cases.size())
      throw InputError(fmt::format("--case {}: the draw has configurations 0..{}", o.only_case, suite.cases.size() - 1));
    const auto one = suite.cases[static_cast<std::size_t>(o.only_case)];
    suite.cases = {one};
    std::printf("%s\n", verify::describe_case(one).c_str());
    const auto r = verify::run_suite(suite, {});
    std::fputs(verify::console_summary(r).c_str(), stdout);
    return verify::exit_code(r);
  }
  std::printf("mfverify random: %zu configurations from seed %llu, %zu schemes, tolerances %s\n", suite.cases.size(),
              static_cast<unsigned long long>(o.seed), suite.schemes.size(), base.tolerances.source.c_str());
  // In batches of 100 cases, so that progress can be shown and memory stays flat.
  std::size_t checks = 0, failed = 0, errors = 0, skipped = 0;
  std::map<int, std::size_t> per_dim;
  std::vector<std::string> lines;
  double seconds = 0;
  for (std::size_t start = 0; start < suite.cases.size(); start += 100) {
    auto batch = suite;
    batch.cases.assign(suite.cases.begin() + static_cast<long>(start),
                       suite.cases.begin() + static_cast<long>(std::min(start + 100, suite.cases.size())));
    const auto r = verify::run_suite(batch, {});
    seconds += r.seconds;
    for (const auto& c : batch.cases) ++per_dim[c.dimension];
    for (const auto& c : r.checks) {
      ++checks;
      if (c.status == verify::CheckStatus::pass) continue;
      if (c.status == verify::CheckStatus::skipped) {  // a kernel too rough for the scheme, ...: not a verdict
        ++skipped;
        continue;
      }
      (c.status == verify::CheckStatus::fail ? failed : errors) += 1;
      if (lines.size() < 200) {
        std::string config;
        for (const auto& cs : batch.cases)
          if (cs.name == c.case_name || c.id.find(cs.name) != std::string::npos) config = verify::describe_case(cs);
        lines.push_back(fmt::format("{} {}: {}\n    {}", verify::to_string(c.status), c.id, c.message, config));
      }
    }
    if (o.progress) std::fprintf(stderr, "  %zu / %zu configurations, %zu checks, %zu failed\n", batch.cases.size() + start,
                                 suite.cases.size(), checks, failed + errors);
  }
  for (const auto& l : lines) std::printf("%s\n", l.c_str());
  std::printf("configurations: %zu (1D %zu, 2D %zu, 3D %zu); checks: %zu; failed: %zu; errors: %zu; skipped: %zu; %.1f s\n",
              suite.cases.size(), per_dim[1], per_dim[2], per_dim[3], checks, failed, errors, skipped, seconds);
  std::printf("RESULT: %s\n", failed + errors == 0 ? "PASS (no false alarm)" : "FAIL");
  return failed + errors == 0 ? exit_code::ok : exit_code::check_failed;
}

}  // namespace mfv::cli
