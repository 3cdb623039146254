// Subcommands of mfverify: options, registration with CLI11, and their run functions.
#pragma once

#include <CLI/CLI.hpp>

#include <string>
#include <vector>

namespace mfv::cli {

namespace exit_code {
inline constexpr int ok = 0;
inline constexpr int check_failed = 1;
inline constexpr int bad_input = 2;
inline constexpr int numerical_failure = 3;
}  // namespace exit_code

struct EvalOptions {
  std::string particles, scheme, kernel, h, field = "f", targets = "all", out, precision = "long-double", interface;
  bool override_sides = false;
  std::string cond_max;
  std::string fallback = "none";
  int order = 0;
  int digits = 0;
};
void register_eval(CLI::App& app, EvalOptions& o);
int run_eval(const EvalOptions& o);

struct GenerateOptions {
  std::string layout, out = "-", function, m, n;
  // lattice
  int dim = 0;
  std::string count, dx, origin, perturb = "0", split_x, field_name = "f", grading = "1", interface;
  bool on_interface = false;
  unsigned long long seed = 1;
  std::string field;
  std::vector<std::string> side_field;
};
void register_generate(CLI::App& app, GenerateOptions& o);
int run_generate(const GenerateOptions& o);

struct SeedTablesOptions {
  std::string published, report;
};
void register_seed_tables(CLI::App& app, SeedTablesOptions& o);
int run_seed_tables(const SeedTablesOptions& o);

/// A data file of MFVerify (suites, references) by its path relative to the source tree: in the
/// installed tree (PREFIX/share/mfverify/...) when this mfverify is installed, else in the sources.
std::string data_path(const std::string& relative);
/// The plugin of built-in mutants, installed or in the build tree.
std::string mutants_plugin_path();

struct RunOptions {
  std::string suite, json, junit, rerun, report;
  std::vector<std::string> filters;
  bool quiet = false, dry_run = false, progress = false;
  std::vector<std::string> plugins;
  bool with_builtins = false;
  // --external
  std::string external, external_name = "external", external_claims, external_dimensions = "1,2,3", external_same_as;
  double external_epsilon = 2.220446049250313e-16, external_timeout = 60;
  bool external_piecewise = false, external_prior = false;
  // mutants
  std::string twins = "ok-*";
  // random
  std::size_t random_count = 1000;
  std::uint64_t random_seed = 20261215;
  std::vector<std::string> random_schemes;
  long random_case = -1;
};
void register_run(CLI::App& app, RunOptions& o);  ///< registers run, bless and oracle
int run_run(const RunOptions& o);
int run_bless(const RunOptions& o);
int run_oracle(const RunOptions& o);
int run_mutants(const RunOptions& o);
int run_random(const RunOptions& o);

struct BenchOptions {
  std::string sections = "rates,threads,scaling,arithmetic,bound,suite";
  std::string schemes = "cspm,rdsph2", dims = "2,3", precision = "double,long-double", kernel = "cubic";
  std::string numbering = "lattice";  ///< or "shuffled" (mfv::shuffle, seed 2)
  std::size_t n = 100000;
  int repeats = 5, max_threads = 2, suite_repeats = 3;
  double h_over_dx = 1.3;
  std::string particles, h, values;
  bool bound = false;
};
void register_bench(CLI::App& app, BenchOptions& o);
int run_bench(const BenchOptions& o);

struct ContinuousOptions {
  std::string particles, scheme, kernel, h, function, interface, domain, targets = "all", tolerance = "1e-11", out;
  std::vector<std::string> side_function;
  bool convergence = false;
  int dim = 0, levels = 5;
  double length = 1, ratio = 2;
};
void register_continuous(CLI::App& app, ContinuousOptions& o);
int run_continuous(const ContinuousOptions& o);

struct ReportOptions {
  bool seed = false, quiet = false;
  std::string suite, out, published;
};
void register_report(CLI::App& app, ReportOptions& o);

struct ConvergeOptions {
  int dim = 0, count = 17, levels = 5;
  std::string scheme, kernel, field, split_x, dx, out;
  std::vector<std::string> side_field;
  double perturb = 0.2, support_over_dx = 3.2, band = 0.3;
  unsigned long long seed = 17;
  bool fixed_h = false, quiet = false;
};
void register_converge(CLI::App& app, ConvergeOptions& o);
int run_converge(const ConvergeOptions& o);
int run_report(const ReportOptions& o);

/// Parses a number given on the command line at long double precision; InputError naming the
/// option otherwise.
long double parse_option_number(const std::string& option, const std::string& text);

/// The comma-separated items of an option value, each trimmed ("1, 2,3" -> "1", "2", "3").
std::vector<std::string> split_commas(const std::string& text);

/// Writes text to a file atomically, or to stdout for "-" or "".
void write_output(const std::string& path, const std::string& text);

}  // namespace mfv::cli
