#include "commands.hpp"

#include "mfv/verify/references/oracle_report.hpp"

#include <cstdio>

namespace mfv::cli {

void register_oracle(CLI::App& app, OracleArgs& o) {
  o.suite = data_path("verify/suites/default.toml");
  auto* oracle = app.add_subcommand("oracle", "Recompute a suite's stored references in 50 digits and report their digits");
  oracle->footer(
      "Every stored long double reference value is recomputed by the independent 50-digit twin\n"
      "(automatic differentiation of the kernels, unscaled Gaussian elimination); prints how many\n"
      "significant digits each stored value holds. Exit 1 if a value is outside its own tolerance.\n"
      "The stored values of your own schemes (--plugin, --external) are compared with the twin of\n"
      "the built-in each claims to equal; one that claims none is reported as skipped.");
  oracle->add_option("suite", o.suite, "suite file (TOML)")->capture_default_str();
  add_scheme_options(oracle, o.schemes);
}

int oracle_command(const OracleArgs& o) {
  (void)load_schemes(o.schemes);
  const auto suite = verify::load_suite(o.suite);
  double min_digits = 0;
  const std::string report = verify::oracle_report(suite, min_digits);
  std::fputs(report.c_str(), stdout);
  return report.find("OUTSIDE TOLERANCE") == std::string::npos ? exit_code::ok : exit_code::check_failed;
}

}  // namespace mfv::cli
