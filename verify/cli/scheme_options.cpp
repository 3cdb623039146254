#include "commands.hpp"

#include "mfv/core/error.hpp"
#include "mfv/core/format.hpp"
#include "mfv/verify/schemes/registry.hpp"

#include <cstdio>

namespace mfv::cli {

namespace {

/// "0,1,-1" -> {0, 1, -1}; InputError naming the option otherwise.
std::vector<int> split_degrees(const std::string& text, const std::string& option) {
  std::vector<int> out;
  for (const auto& cell : split_commas(text)) {
    const auto v = parse_integer(cell);
    if (!v || *v < -1 || *v > 3) throw InputError(option + ": '" + cell + "' is not an integer from -1 to 3 (a comma-separated list)");
    out.push_back(static_cast<int>(*v));
  }
  return out;
}

}  // namespace

void add_scheme_options(CLI::App* cmd, SchemeArgs& a) {
  cmd->add_option("--plugin", a.plugins, "load the schemes of a plugin (a shared library speaking the C ABI, docs/plugins.md; "
                                         "repeatable)");
  auto* external = cmd->add_option("--external", a.external.command,
                                   "a scheme run as a subprocess: CMD gets --particles IN.csv --out OUT.csv --kernel K --h H "
                                   "--dimension D --outputs LIST appended (docs/external.md)");
  const auto needs_external = [&](CLI::Option* o) { o->needs(external); };
  needs_external(cmd->add_option("--name", a.external.name, "with --external: the scheme's name")->capture_default_str());
  needs_external(cmd->add_option("--claims", a.external.claims,
                                 "with --external (required): reproduced degree per derivative order, value first, e.g. 0,1 for CSPM; "
                                 "then NAME=DEGREE per operator output, e.g. lap=0"));
  needs_external(cmd->add_option("--dimensions", a.external.dimensions, "with --external: dimensions it supports")->capture_default_str());
  needs_external(cmd->add_option("--epsilon", a.external.epsilon, "with --external: unit round-off of its arithmetic (default: double's)"));
  needs_external(cmd->add_option("--timeout", a.external.timeout, "with --external: seconds per call before it is killed")->capture_default_str());
  needs_external(cmd->add_option("--same-as", a.external.same_as, "with --external: a built-in scheme it claims to equal (values compared)"));
  needs_external(cmd->add_flag("--piecewise", a.external.piecewise, "with --external: its claims hold for a different polynomial per side"));
  needs_external(cmd->add_flag("--prior-gradient", a.external.prior_gradient,
                               "with --external: it reads a prior gradient (columns f_x, f_y, f_z)"));
}

std::vector<std::string> load_schemes(const SchemeArgs& a) {
  std::vector<std::string> added;
  for (const auto& path : a.plugins) {
    const auto p = verify::load_plugin(path);
    added.insert(added.end(), p.schemes.begin(), p.schemes.end());
    if (!p.schemes.empty()) std::fprintf(stderr, "plugin %s (%s): %zu scheme(s)\n", p.name.c_str(), path.c_str(), p.schemes.size());
  }
  if (a.external.command.empty()) return added;
  verify::ExternalSpec e;
  e.name = a.external.name;
  e.command = a.external.command;
  e.dimensions = 0;
  for (const auto& d : split_degrees(a.external.dimensions, "--dimensions")) {
    if (d < 1 || d > 3) throw InputError("--dimensions: " + std::to_string(d) + " is not 1, 2 or 3");
    e.dimensions |= 1u << (d - 1);
  }
  if (a.external.claims.empty()) throw InputError("--external needs --claims (e.g. --claims 0,1 for value and gradient)");
  // Degrees per derivative order, value first, and NAME=DEGREE for an operator output (lap=0).
  std::string orders;
  for (const auto& item : split_commas(a.external.claims)) {
    if (const auto eq = item.find('='); eq != std::string::npos) {
      const auto d = split_degrees(item.substr(eq + 1), "--claims " + item.substr(0, eq));
      if (d.size() != 1) throw InputError("--claims: expected NAME=DEGREE, got '" + item + "'");
      e.operator_claims.emplace_back(item.substr(0, eq), d.front());
    } else {
      if (!e.operator_claims.empty())
        throw InputError("--claims: the degrees per derivative order come before NAME=DEGREE, got '" + a.external.claims + "'");
      orders += (orders.empty() ? "" : ",") + item;
    }
  }
  if (!orders.empty()) e.claimed_degree = split_degrees(orders, "--claims");
  e.piecewise = a.external.piecewise;
  e.needs_prior_gradient = a.external.prior_gradient;
  e.epsilon = a.external.epsilon;
  e.timeout = a.external.timeout;
  e.same_as = a.external.same_as;
  verify::register_external(e);
  added.push_back(e.name);
  return added;
}

std::string scheme_options_text(const SchemeArgs& a) {
  const auto quote = [](const std::string& t) { return t.find_first_of(" '\"$") == std::string::npos ? t : "'" + t + "'"; };
  std::string out;
  for (const auto& p : a.plugins) out += " --plugin " + quote(p);
  const auto& e = a.external;
  if (e.command.empty()) return out;
  out += " --external " + quote(e.command) + " --name " + quote(e.name) + " --claims " + e.claims;
  if (e.dimensions != "1,2,3") out += " --dimensions " + e.dimensions;
  if (!e.same_as.empty()) out += " --same-as " + e.same_as;
  if (e.piecewise) out += " --piecewise";
  if (e.prior_gradient) out += " --prior-gradient";
  return out;
}

std::string scheme_to_use(const std::string& scheme, const SchemeArgs& a) {
  if (!scheme.empty()) return scheme;
  if (!a.external.command.empty()) return a.external.name;
  throw InputError("give the scheme with --scheme NAME (a built-in, a scheme of --plugin, or --external with its --name)");
}

}  // namespace mfv::cli
