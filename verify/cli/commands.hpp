// The commands of mfverify: per command, the arguments it parses (XxxArgs), its registration
// with CLI11 and the function that runs it and returns its exit code (mfv/cli/options.hpp).
#pragma once

#include "mfv/cli/options.hpp"
#include "mfv/verify/checks/convergence.hpp"
#include "mfv/verify/reports/compare.hpp"

#include <CLI/CLI.hpp>

#include <cstdint>
#include <string>
#include <vector>

namespace mfv::cli {

/// An external (subprocess) scheme described on the command line (docs/external.md).
struct ExternalArgs {
  std::string command, name = "external", claims, dimensions = "1,2,3", same_as;
  double epsilon = 2.220446049250313e-16, timeout = 60;
  bool piecewise = false, prior_gradient = false;
};

/// The user's schemes a command takes: plugins, and one external scheme with its claims. Every
/// command that takes a scheme takes these, with the same meaning.
struct SchemeArgs {
  std::vector<std::string> plugins;
  ExternalArgs external;
};
/// Registers --plugin, --external and the external scheme's options (which need --external).
void add_scheme_options(CLI::App* cmd, SchemeArgs& a);
/// Loads the plugins and registers the external scheme; returns the names of the schemes they
/// bring, in order. InputError for a plugin that does not load or an external scheme described
/// wrongly.
std::vector<std::string> load_schemes(const SchemeArgs& a);
/// The options as a command line would give them (" --plugin P --external 'CMD' --name N ..."),
/// for the reports that name the command that regenerates them; empty without user schemes.
std::string scheme_options_text(const SchemeArgs& a);
/// The scheme a one-scheme command uses: --scheme, else the --external scheme's name.
std::string scheme_to_use(const std::string& scheme, const SchemeArgs& a);

struct EvalArgs {
  std::string particles, scheme, kernel, h, field = "f", targets = "all", out, precision = "long-double", interface;
  SchemeArgs schemes;
  bool override_sides = false;
  std::string cond_max;
  std::string fallback = "none";
  std::string op = "derivatives";
  std::string periodic;  ///< AXIS=LO:HI,... (empty: no periodic axis)
  std::string h_mode;    ///< with --h per-particle: gather (default), scatter, mean, average
  std::string h5_group = "/";
  int order = 0;
  int digits = 0;
};
void register_eval(CLI::App& app, EvalArgs& a);
int eval_command(const EvalArgs& a);

struct GenerateArgs {
  std::string layout, out = "-", function, m, n, h5_group = "/";
  // lattice
  int dim = 0;
  std::string count, dx, origin, perturb = "0", split_x, field_name = "f", grading = "1", interface;
  std::string h_over_spacing;  ///< an h column h_j = ETA V_j^(1/d) (empty: none)
  int step = 1;                ///< a stepped lattice: the upper half along x at step dx
  int walls = 0;               ///< layers of wall particles (lattice, circle)
  std::string radius;          ///< circle: its radius
  bool on_interface = false;
  unsigned long long seed = 1;
  std::string field;
  std::vector<std::string> side_field;
  std::vector<std::string> component;  ///< NAME=EXPR: further field columns (a vector field's components)
};
void register_generate(CLI::App& app, GenerateArgs& a);
int generate_command(const GenerateArgs& a);

struct SeedTablesArgs {
  std::string published, report;
};
void register_seed_tables(CLI::App& app, SeedTablesArgs& a);
int seed_tables_command(const SeedTablesArgs& a);

struct RunArgs {
  std::string suite, json, junit, rerun, report, skipped = "fail", vtk;
  std::vector<std::string> filters;
  bool quiet = false, progress = false;
  bool with_builtins = false;
  SchemeArgs schemes;
};
void register_run(CLI::App& app, RunArgs& a);
int run_command(const RunArgs& a);

struct BlessArgs {
  std::string suite;
  std::vector<std::string> filters;
  bool dry_run = false;
  SchemeArgs schemes;
};
void register_bless(CLI::App& app, BlessArgs& a);
int bless_command(const BlessArgs& a);

struct OracleArgs {
  std::string suite;
  SchemeArgs schemes;
};
void register_oracle(CLI::App& app, OracleArgs& a);
int oracle_command(const OracleArgs& a);

struct MutantsArgs {
  std::string suite, twins = "ok-*";
  std::vector<std::string> filters;
  SchemeArgs schemes;  ///< the broken schemes: by default the plugin of built-in mutants
};
void register_mutants(CLI::App& app, MutantsArgs& a);
int mutants_command(const MutantsArgs& a);

struct RandomArgs {
  std::size_t count = 1000;
  std::uint64_t seed = 20261215;
  std::vector<std::string> scheme_names;
  SchemeArgs schemes;
  bool progress = false;
  long only_case = -1;
};
void register_random(CLI::App& app, RandomArgs& a);
int random_command(const RandomArgs& a);

struct ContinuousArgs {
  std::string particles, scheme, kernel, h, function, interface, domain, targets = "all", tolerance = "1e-11", out,
      op = "derivatives", h_mode, h_field, h5_group = "/";
  SchemeArgs schemes;
  std::vector<std::string> side_function, component;
  bool convergence = false;
  int dim = 0, levels = 5;
  double length = 1, ratio = 2;
};
void register_continuous(CLI::App& app, ContinuousArgs& a);
int continuous_command(const ContinuousArgs& a);

struct CompareArgs {
  std::string base, head, markdown, drift, policy;
  bool fail_on_drift = false;
};
void register_compare(CLI::App& app, CompareArgs& a);
int compare_command(const CompareArgs& a);
/// compare's options --markdown, --drift, --fail-on-drift, --policy (mfverify compare, history compare).
void add_compare_options(CLI::App* cmd, std::string& markdown, std::string& drift, bool& fail_on_drift, std::string& policy);
/// The comparison's policy: `policy` (default reference/compare.toml), its drift replaced by
/// `drift` when given (InputError unless a factor above 1).
verify::ComparePolicy compare_policy(const std::string& policy, const std::string& drift);
/// Prints the comparison of BASE against HEAD (and writes its Markdown to `markdown` when given);
/// returns compare's exit code.
int report_comparison(const verify::ResultsFile& base, const verify::ResultsFile& head, const verify::ComparePolicy& policy,
                      const std::string& markdown, bool fail_on_drift);

struct HistoryArgs {
  std::string db, commit, date, label, results, suite, out, base, head, markdown, drift, policy;
  std::size_t last = 0;
  bool fail_on_drift = false;
};
void register_history(CLI::App& app, HistoryArgs& a);
int history_command(const CLI::App& app, const HistoryArgs& a);

struct ReportArgs {
  bool seed = false, quiet = false;
  std::string suite, out, published;
  SchemeArgs schemes;
};
void register_report(CLI::App& app, ReportArgs& a);
int report_command(const ReportArgs& a);

/// The study's options are verify::ConvergeSpec's (the Python module's converge() shares them).
struct ConvergeArgs : verify::ConvergeSpec {
  std::string out, json;
  bool quiet = false;
  SchemeArgs schemes;
};
void register_converge(CLI::App& app, ConvergeArgs& a);
int converge_command(const ConvergeArgs& a);

struct KernelsArgs {
  bool table = false;
  std::vector<std::string> kernels;
  std::vector<int> dims;
};
void register_kernels(CLI::App& app, KernelsArgs& a);
int kernels_command(const KernelsArgs& a);

}  // namespace mfv::cli
