// The commands of mfverify: per command, the arguments it parses (XxxArgs), its registration
// with CLI11 and the function that runs it and returns its exit code (mfv/cli/options.hpp).
#pragma once

#include "mfv/cli/options.hpp"

#include <CLI/CLI.hpp>

#include <cstdint>
#include <string>
#include <vector>

namespace mfv::cli {

struct EvalArgs {
  std::string particles, scheme, kernel, h, field = "f", targets = "all", out, precision = "long-double", interface;
  bool override_sides = false;
  std::string cond_max;
  std::string fallback = "none";
  int order = 0;
  int digits = 0;
};
void register_eval(CLI::App& app, EvalArgs& a);
int eval_command(const EvalArgs& a);

struct GenerateArgs {
  std::string layout, out = "-", function, m, n;
  // lattice
  int dim = 0;
  std::string count, dx, origin, perturb = "0", split_x, field_name = "f", grading = "1", interface;
  bool on_interface = false;
  unsigned long long seed = 1;
  std::string field;
  std::vector<std::string> side_field;
};
void register_generate(CLI::App& app, GenerateArgs& a);
int generate_command(const GenerateArgs& a);

struct SeedTablesArgs {
  std::string published, report;
};
void register_seed_tables(CLI::App& app, SeedTablesArgs& a);
int seed_tables_command(const SeedTablesArgs& a);

/// An external (subprocess) scheme described on the command line (docs/external.md).
struct ExternalArgs {
  std::string command, name = "external", claims, dimensions = "1,2,3", same_as;
  double epsilon = 2.220446049250313e-16, timeout = 60;
  bool piecewise = false, prior_gradient = false;
};

struct RunArgs {
  std::string suite, json, junit, rerun, report;
  std::vector<std::string> filters;
  bool quiet = false, progress = false;
  std::vector<std::string> plugins;
  bool with_builtins = false;
  ExternalArgs external;
};
void register_run(CLI::App& app, RunArgs& a);
int run_command(const RunArgs& a);

struct BlessArgs {
  std::string suite;
  std::vector<std::string> filters;
  bool dry_run = false;
};
void register_bless(CLI::App& app, BlessArgs& a);
int bless_command(const BlessArgs& a);

struct OracleArgs {
  std::string suite;
};
void register_oracle(CLI::App& app, OracleArgs& a);
int oracle_command(const OracleArgs& a);

struct MutantsArgs {
  std::string suite, twins = "ok-*";
  std::vector<std::string> plugins, filters;
};
void register_mutants(CLI::App& app, MutantsArgs& a);
int mutants_command(const MutantsArgs& a);

struct RandomArgs {
  std::size_t count = 1000;
  std::uint64_t seed = 20261215;
  std::vector<std::string> schemes, plugins;
  bool progress = false;
  long only_case = -1;
};
void register_random(CLI::App& app, RandomArgs& a);
int random_command(const RandomArgs& a);

struct ContinuousArgs {
  std::string particles, scheme, kernel, h, function, interface, domain, targets = "all", tolerance = "1e-11", out;
  std::vector<std::string> side_function;
  bool convergence = false;
  int dim = 0, levels = 5;
  double length = 1, ratio = 2;
};
void register_continuous(CLI::App& app, ContinuousArgs& a);
int continuous_command(const ContinuousArgs& a);

struct ReportArgs {
  bool seed = false, quiet = false;
  std::string suite, out, published;
};
void register_report(CLI::App& app, ReportArgs& a);
int report_command(const ReportArgs& a);

struct ConvergeArgs {
  int dim = 0, count = 17, levels = 5;
  std::string scheme, kernel, field, split_x, dx, out;
  std::vector<std::string> side_field;
  double perturb = 0.2, support_over_dx = 3.2, band = 0.3;
  unsigned long long seed = 17;
  bool fixed_h = false, quiet = false;
};
void register_converge(CLI::App& app, ConvergeArgs& a);
int converge_command(const ConvergeArgs& a);

}  // namespace mfv::cli
