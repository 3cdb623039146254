#include "commands.hpp"

#include "mfv/verify/runner/mutants.hpp"
#include "mfv/verify/schemes/registry.hpp"

#include <cstdio>

namespace mfv::cli {

void register_mutants(CLI::App& app, MutantsArgs& o) {
  o.suite = data_path("verify/suites/default.toml");
  auto* mutants = app.add_subcommand("mutants", "Detection power: run the suite on deliberately broken schemes and print the kill rate");
  mutants->footer(
      "Loads broken schemes (--plugin, --external; default: the plugin of mutants built with mfverify,\n"
      "verify/mutants/mutants.cpp:\n"
      "sign errors, a dropped Taylor term, a wrong factorial, wrong h powers, a missing self term,\n"
      "transposed matrices, a dropped neighbour shell, the wrong neighbour subset, kernel derivatives\n"
      "w.r.t. the wrong argument, V = rho/m, float arithmetic, ...) and runs the suite's reproduction,\n"
      "moment and same-as checks on each, alone. Prints which checks flagged each mutant, the kill\n"
      "rate and the survivors with what shows them equivalent. Schemes matching --twins are the\n"
      "unmutated twins: they must pass. Exit 0 when no twin fails and every survivor is equivalent\n"
      "to the scheme it claims to equal; 1 otherwise.");
  mutants->add_option("suite", o.suite, "suite file (TOML)")->capture_default_str();
  mutants->add_option("--filter", o.filters, "run only checks whose id matches GLOB (repeatable)");
  mutants->add_option("--twins", o.twins, "glob of the unmutated twins' names")->capture_default_str();
  add_scheme_options(mutants, o.schemes);
}

int mutants_command(const MutantsArgs& o) {
  // The broken schemes: the plugins and the external scheme given, else the built-in mutants.
  std::vector<std::string> plugins = o.schemes.plugins;
  if (plugins.empty() && o.schemes.external.command.empty()) plugins.push_back(mutants_plugin_path());
  std::vector<std::string> schemes;
  for (const auto& path : plugins) {
    const auto p = verify::load_plugin(path);
    schemes.insert(schemes.end(), p.schemes.begin(), p.schemes.end());
    std::printf("plugin %s (%s): %zu schemes\n", p.name.c_str(), path.c_str(), p.schemes.size());
  }
  SchemeArgs external_only;
  external_only.external = o.schemes.external;
  for (const auto& name : load_schemes(external_only)) schemes.push_back(name);
  const auto suite = verify::load_suite(o.suite);
  std::printf("suite '%s' (%s)\n\n", suite.name.c_str(), o.suite.c_str());
  verify::RunOptions options;
  options.filters = o.filters;
  const auto summary = verify::run_mutants(suite, schemes, o.twins, options);
  std::fputs(verify::mutants_report(summary).c_str(), stdout);
  return verify::mutants_exit_code(summary);
}

}  // namespace mfv::cli
