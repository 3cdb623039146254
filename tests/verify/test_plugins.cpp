// Plugins: the example CSPM plugin (double precision, C ABI only) gets the verdicts of the
// built-in cspm on every case of the default suite; loading errors and a failing plugin scheme
// are reported as such.
#define BOOST_TEST_MODULE plugins
#include "test_support.hpp"

#include "mfv/core/error.hpp"
#include "mfv/verify/runner/mutants.hpp"
#include "mfv/verify/schemes/registry.hpp"
#include "mfv/verify/runner/runner.hpp"
#include "mfv/verify/suite/suite.hpp"

#include <algorithm>
#include <cfloat>
#include <cstdio>
#include <functional>
#include <cstring>
#include <map>
#include <tuple>

BOOST_TEST_DONT_PRINT_LOG_VALUE(mfv::verify::CheckStatus)

namespace {

using Key = std::tuple<std::string, std::string, std::string, std::string, std::string>;  // type, case, kernel, class, output

std::map<Key, const mfv::verify::CheckResult*> by_unit(const mfv::verify::RunResult& r) {
  std::map<Key, const mfv::verify::CheckResult*> m;
  for (const auto& c : r.checks) m[{c.type, c.case_name, c.kernel, c.particle_class, c.derivative}] = &c;
  return m;
}

std::string message_of(const std::function<void()>& f) {
  try {
    f();
  } catch (const mfv::InputError& e) {
    return e.what();
  }
  return "(no error)";
}

int failing(void*, const mfv_stencil_v1* s, long double* out, long double* cond, char* message, size_t size) {
  if (s->particle == 3) {
    std::snprintf(message, size, "the user's scheme ran out of patience");
    return MFV_STATUS_ERROR;
  }
  out[0] = s->f[s->self];
  *cond = 1;
  return MFV_STATUS_OK;
}

/// A valid one-output 1D scheme table entry that evaluates with `failing`.
mfv_scheme_v1 minimal_scheme(const char* name) {
  mfv_scheme_v1 s{};
  s.name = name;
  s.dimensions = 1;
  s.derivative_order = 0;
  s.claimed_degree[0] = 0;
  s.kernel_order = 0;
  s.epsilon = DBL_EPSILON;
  s.evaluate = failing;
  return s;
}

}  // namespace

BOOST_AUTO_TEST_CASE(example_plugin_gets_the_builtin_verdicts) {
  const auto p = mfv::verify::load_plugin(MFV_CSPM_PLUGIN);
  BOOST_TEST(p.schemes == std::vector<std::string>{"user-cspm"});
  BOOST_TEST(mfv::verify::scheme_epsilon("user-cspm") == DBL_EPSILON);
  BOOST_TEST(mfv::verify::load_plugin(MFV_CSPM_PLUGIN).schemes.empty());  // loading twice: a no-op

  const auto suite = mfv::verify::load_suite(mfv::test::source_path("verify/suites/default.toml"));
  mfv::verify::RunOptions builtin;
  builtin.filters = {"reproduction/*/*/cspm", "moments/*/*/cspm"};
  const auto a = mfv::verify::run_suite(suite, builtin);
  auto with_plugin = suite;
  mfv::verify::adopt_schemes(with_plugin, {"user-cspm"}, false);
  BOOST_TEST(with_plugin.schemes.size() == 1u);
  mfv::verify::RunOptions plugin;
  plugin.filters = {"reproduction/*/*/user-cspm", "moments/*/*/user-cspm"};
  const auto b = mfv::verify::run_suite(with_plugin, plugin);

  BOOST_TEST(a.checks.size() > 100u);
  BOOST_TEST(a.checks.size() == b.checks.size());
  const auto mb = by_unit(b);
  for (const auto& c : a.checks) {
    BOOST_TEST_CONTEXT(c.id) {
      // The operators cspm lacks (the Laplacian; the curl in 1D) are skipped for both.
      if (c.status == mfv::verify::CheckStatus::skipped && c.skip == mfv::verify::Skip::not_applicable) continue;
      BOOST_TEST(c.status == mfv::verify::CheckStatus::pass);
      const auto it = mb.find({c.type, c.case_name, c.kernel, c.particle_class, c.derivative});
      BOOST_REQUIRE(it != mb.end());
      BOOST_TEST(it->second->status == c.status);
      BOOST_TEST(it->second->achieved == c.achieved);
      BOOST_TEST(it->second->claimed == c.claimed);
      BOOST_TEST(it->second->n_not_evaluated == c.n_not_evaluated);
    }
  }
}

// ABI version 2: a plugin whose only output is an operator (Brookshaw's Laplacian, in double)
// gets the built-in brookshaw's verdicts on every reproduction check of the default suite
// (derivatives and laplacian) and equals it to round-off in every same-as check.
BOOST_AUTO_TEST_CASE(abi_v2_plugin_claims_a_laplacian) {
  const auto p = mfv::verify::load_plugin(MFV_BROOKSHAW_PLUGIN);
  BOOST_TEST(p.schemes == std::vector<std::string>{"user-brookshaw"});
  const auto scheme = mfv::verify::find_scheme<2>("user-brookshaw");
  BOOST_REQUIRE(scheme);
  BOOST_TEST(mfv::output_names<2>(scheme->outputs()) == std::vector<std::string>{"lap"});
  BOOST_TEST(scheme->claimed_degree(mfv::laplacian_output<2>()) == 0);

  const auto suite = mfv::verify::load_suite(mfv::test::source_path("verify/suites/default.toml"));
  mfv::verify::RunOptions builtin;
  builtin.filters = {"reproduction/*/*/brookshaw"};
  const auto a = mfv::verify::run_suite(suite, builtin);
  auto with_plugin = suite;
  mfv::verify::adopt_schemes(with_plugin, {"user-brookshaw"}, false);
  mfv::verify::RunOptions plugin;
  plugin.filters = {"reproduction/*/*/user-brookshaw", "same-as/*/*/user-brookshaw"};
  const auto b = mfv::verify::run_suite(with_plugin, plugin);
  std::size_t same_as = 0, lap = 0;
  for (const auto& c : b.checks)
    BOOST_TEST_CONTEXT(c.id) {
      same_as += c.type == "same-as";
      BOOST_TEST((c.status == mfv::verify::CheckStatus::pass ||
                  (c.status == mfv::verify::CheckStatus::skipped && c.skip == mfv::verify::Skip::not_applicable)),
                 c.message);
    }
  BOOST_TEST(same_as >= 90u);  // 92: every lattice case, kernel and class
  const auto mb = by_unit(b);
  for (const auto& c : a.checks) {
    if (c.status == mfv::verify::CheckStatus::skipped) continue;
    BOOST_TEST_CONTEXT(c.id) {
      lap += c.derivative == "lap";
      const auto it = mb.find({c.type, c.case_name, c.kernel, c.particle_class, c.derivative});
      BOOST_REQUIRE(it != mb.end());
      BOOST_TEST((it->second->status == c.status));
      BOOST_TEST(it->second->achieved == c.achieved);
      BOOST_TEST(it->second->claimed == c.claimed);
    }
  }
  BOOST_TEST(lap == same_as);
}

BOOST_AUTO_TEST_CASE(loading_errors_are_named) {
  BOOST_TEST(message_of([] { mfv::verify::load_plugin("/nonexistent/libx.so"); }).find("no such plugin file") != std::string::npos);
  const std::string not_a_library = mfv::test::source_path("verify/suites/default.toml");
  BOOST_TEST(message_of([&] { mfv::verify::load_plugin(not_a_library); }).find("cannot load the plugin") != std::string::npos);

  mfv_scheme_v1 s = minimal_scheme("t-ok");
  mfv_plugin_v1 table{MFV_PLUGIN_ABI_VERSION_3 + 1, "t", 1, &s};
  const std::string mismatch = "built for plugin ABI version " + std::to_string(MFV_PLUGIN_ABI_VERSION_3 + 1) +
                               ", this mfverify speaks versions 1, 2 and 3";
  BOOST_TEST(message_of([&] { mfv::verify::register_plugin(&table, "t.so"); }).find(mismatch) != std::string::npos);
  table.abi_version = MFV_PLUGIN_ABI_VERSION;
  s.name = "cspm";
  BOOST_TEST(message_of([&] { mfv::verify::register_plugin(&table, "t.so"); }).find("taken by a built-in") != std::string::npos);
  s.name = "t-ok";
  s.dimensions = 0;
  BOOST_TEST(message_of([&] { mfv::verify::register_plugin(&table, "t.so"); }).find("dimensions must be a mask") != std::string::npos);
  s.dimensions = 1;
  s.evaluate = nullptr;
  BOOST_TEST(message_of([&] { mfv::verify::register_plugin(&table, "t.so"); }).find("no evaluate function") != std::string::npos);
  s.evaluate = failing;
  s.claimed_degree[0] = 7;
  BOOST_TEST(message_of([&] { mfv::verify::register_plugin(&table, "t.so"); }).find("claimed_degree[0] must be -1..3") != std::string::npos);
  BOOST_TEST(!mfv::verify::known_scheme("t-ok"));  // nothing was registered by the failed attempts
}

// A plugin scheme that fails (MFV_STATUS_ERROR) makes its case an error naming the particle and
// the plugin's message; it does not crash the run or pass silently.
BOOST_AUTO_TEST_CASE(a_failing_plugin_scheme_is_an_error) {
  static const mfv_scheme_v1 s = minimal_scheme("t-failing");
  static const mfv_plugin_v1 table{MFV_PLUGIN_ABI_VERSION, "t", 1, &s};
  mfv::verify::register_plugin(&table, "in-test");
  auto suite = mfv::verify::load_suite(mfv::test::source_path("verify/suites/default.toml"));
  mfv::verify::adopt_schemes(suite, {"t-failing"}, false);
  mfv::verify::RunOptions o;
  o.filters = {"reproduction/1d-uniform/cubic/t-failing", "case/*"};
  const auto r = mfv::verify::run_suite(suite, o);
  BOOST_REQUIRE(!r.checks.empty());
  bool found = false;
  for (const auto& c : r.checks)
    if (c.status == mfv::verify::CheckStatus::error &&
        c.message.find("plugin scheme 't-failing' (in-test) failed at particle 3: the user's scheme ran out of patience") !=
            std::string::npos)
      found = true;
  BOOST_TEST(found);
  BOOST_TEST(mfv::verify::exit_code(r) == 2);
}

// ---------------------------------------------------------------------------------------------
// External schemes (subprocess protocol)

namespace {

mfv::verify::ExternalSpec cspm_external(const std::string& name, const std::string& command) {
  mfv::verify::ExternalSpec e;
  e.name = name;
  e.command = command;
  e.claimed_degree = {0, 1};
  e.same_as = "cspm";
  return e;
}

/// Runs the suite's reproduction checks for the built-in cspm and for `name` on the cases
/// matching case_glob; requires the same verdict for every unit and a passing same-as check on
/// every case, kernel, class and output.
void same_verdicts_as_builtin(const std::string& name, const std::string& case_glob, const std::string& kernel_glob = "*") {
  const auto suite = mfv::verify::load_suite(mfv::test::source_path("verify/suites/default.toml"));
  mfv::verify::RunOptions builtin;
  builtin.filters = {"reproduction/" + case_glob + "/" + kernel_glob + "/cspm"};
  const auto a = mfv::verify::run_suite(suite, builtin);
  auto with_external = suite;
  mfv::verify::adopt_schemes(with_external, {name}, false);
  mfv::verify::RunOptions external;
  external.filters = {"reproduction/" + case_glob + "/" + kernel_glob + "/" + name,
                      "same-as/" + case_glob + "/" + kernel_glob + "/" + name, "case/*"};
  const auto b = mfv::verify::run_suite(with_external, external);
  for (const auto& c : b.checks)  // the operators cspm lacks (the Laplacian; the curl in 1D) are skipped for both
    BOOST_TEST_CONTEXT(c.id) {
      BOOST_TEST((c.status == mfv::verify::CheckStatus::pass ||
                  (c.status == mfv::verify::CheckStatus::skipped && c.skip == mfv::verify::Skip::not_applicable)),
                 c.message);
    }
  BOOST_TEST(a.checks.size() >= 10u);
  std::size_t same_as = 0;
  for (const auto& c : b.checks) same_as += c.type == "same-as";
  BOOST_TEST(same_as >= 10u);
  BOOST_TEST(b.checks.size() == a.checks.size() + same_as);
  const auto mb = by_unit(b);
  for (const auto& c : a.checks) {
    BOOST_TEST_CONTEXT(c.id) {
      const auto it = mb.find({c.type, c.case_name, c.kernel, c.particle_class, c.derivative});
      BOOST_REQUIRE(it != mb.end());
      BOOST_TEST(it->second->status == c.status);
      BOOST_TEST(it->second->achieved == c.achieved);
      BOOST_TEST(it->second->claimed == c.claimed);
      BOOST_TEST(it->second->n_not_evaluated == c.n_not_evaluated);
    }
  }
}

std::string external_error(const std::string& name, const std::string& command, double timeout = 60) {
  auto e = cspm_external(name, command);
  e.timeout = timeout;
  e.same_as.clear();
  mfv::verify::register_external(e);
  auto suite = mfv::verify::load_suite(mfv::test::source_path("verify/suites/default.toml"));
  mfv::verify::adopt_schemes(suite, {name}, false);
  mfv::verify::RunOptions o;
  o.filters = {"reproduction/1d-uniform/cubic/" + name, "case/*"};
  const auto r = mfv::verify::run_suite(suite, o);
  BOOST_TEST(mfv::verify::exit_code(r) == 2);
  for (const auto& c : r.checks)
    if (c.status == mfv::verify::CheckStatus::error) return c.message;
  return "(no error)";
}

}  // namespace

// The subprocess protocol's acceptance test: CSPM in Python with only the standard library, through
// the subprocess protocol, gets the verdicts of the built-in cspm (and its values, to round-off).
// Quick tier: the 1D and 2D cases with the cubic kernel (31 calls: each one starts Python).
// Full tier: every case and kernel of the default suite.
BOOST_AUTO_TEST_CASE(python_external_gets_the_builtin_verdicts) {
  mfv::verify::register_external(cspm_external("py-cspm", "python3 " + mfv::test::source_path("examples/external/cspm.py")));
  same_verdicts_as_builtin("py-cspm", "1d-*", "cubic");
  same_verdicts_as_builtin("py-cspm", "2d-*", "cubic");
}

// A subprocess scheme whose output is an operator (examples/external/laplacian.py, a normalised
// Brookshaw Laplacian, --claims lap=0): its Laplacian is judged on the monomials like any other
// output. Exact for constants everywhere and for linears on the uniform lattice's interior
// (symmetric stencils); claiming linears fails on perturbed particles, naming lap.
BOOST_AUTO_TEST_CASE(python_external_claims_a_laplacian) {
  const std::string command = "python3 " + mfv::test::source_path("examples/external/laplacian.py");
  const auto run_with = [&](const std::string& name, int claim) {
    mfv::verify::ExternalSpec e;
    e.name = name;
    e.command = command;
    e.operator_claims = {{"lap", claim}};
    mfv::verify::register_external(e);
    auto suite = mfv::verify::load_suite(mfv::test::source_path("verify/suites/default.toml"));
    mfv::verify::adopt_schemes(suite, {name}, false);
    mfv::verify::RunOptions o;
    o.filters = {"reproduction/2d-uniform/cubic/" + name, "reproduction/2d-perturbed/cubic/" + name};
    return mfv::verify::run_suite(suite, o);
  };
  const auto ok = run_with("py-lap-0", 0);
  BOOST_TEST(mfv::verify::exit_code(ok) == 0);
  std::map<std::string, int> achieved;
  for (const auto& c : ok.checks)
    if (c.derivative == "lap") achieved[c.particle_class] = c.achieved;
  BOOST_TEST(achieved.size() == 5u);  // interior-uniform, interior-perturbed, boundary, corner, interface
  BOOST_TEST(achieved["interior-uniform"] >= 1);
  BOOST_TEST(achieved["interior-perturbed"] == 0);
  const auto strong = run_with("py-lap-1", 1);
  BOOST_TEST(mfv::verify::exit_code(strong) == 1);
  bool named = false;
  for (const auto& c : strong.checks)
    named = named || (c.status == mfv::verify::CheckStatus::fail &&
                      c.message.find("py-lap-1 2D interior-perturbed lap: reproduces degree 0, claims 1") == 0);
  BOOST_TEST(named);
}

BOOST_AUTO_TEST_CASE(python_external_every_case, *boost::unit_test::label("full")) {
  mfv::verify::register_external(cspm_external("py-cspm-all", "python3 " + mfv::test::source_path("examples/external/cspm.py")));
  same_verdicts_as_builtin("py-cspm-all", "*");
}

BOOST_AUTO_TEST_CASE(cpp_external_gets_the_builtin_verdicts) {
  mfv::verify::register_external(cspm_external("cpp-cspm", MFV_CSPM_EXTERNAL));
  same_verdicts_as_builtin("cpp-cspm", "*");
}

BOOST_AUTO_TEST_CASE(plugin_same_as_passes) {
  mfv::verify::load_plugin(MFV_CSPM_PLUGIN);
  auto suite = mfv::verify::load_suite(mfv::test::source_path("verify/suites/default.toml"));
  mfv::verify::adopt_schemes(suite, {"user-cspm"}, false);
  mfv::verify::RunOptions o;
  o.filters = {"same-as/*"};
  const auto r = mfv::verify::run_suite(suite, o);
  BOOST_TEST(r.checks.size() > 50u);
  double worst = 0;
  for (const auto& c : r.checks) {
    BOOST_TEST_CONTEXT(c.id) { BOOST_TEST(c.status == mfv::verify::CheckStatus::pass, c.message); }
    worst = std::max(worst, c.worst_ratio);
  }
  std::printf("same-as, example plugin (double) vs built-in cspm: %zu checks, worst err / tol %.3g\n", r.checks.size(), worst);
}

BOOST_AUTO_TEST_CASE(external_failures_are_reported_as_such) {
  const std::string py = "python3 -c 'import sys; a = sys.argv; open(a[a.index(\"--out\") + 1], \"w\").write(";
  BOOST_TEST(external_error("x-exit", "echo the solver is unhappy >&2; false").find("exited with status 1") != std::string::npos);
  BOOST_TEST(external_error("x-exit2", "echo the solver is unhappy >&2; false").find("the solver is unhappy") != std::string::npos);
  BOOST_TEST(external_error("x-missing", "/nonexistent/solver").find("status 127 (command not found)") != std::string::npos);
  BOOST_TEST(external_error("x-timeout", "sleep 20; true", 0.3).find("did not finish within 0.3 s and was killed") != std::string::npos);
  BOOST_TEST(external_error("x-nothing", "true").find("exited 0 but wrote no output file") != std::string::npos);
  BOOST_TEST(external_error("x-garbage", py + "\"index,value,d_x,cond,status\\n0,abc,1,1,ok\\n\")' --").find(
                 "malformed output: output:2: column 'value': 'abc' is not a finite number") != std::string::npos);
  BOOST_TEST(external_error("x-short", py + "\"index,value,d_x,cond,status\\n0,1,0,1,ok\\n\")' --").find(
                 "no row for particle 1") != std::string::npos);
}

BOOST_AUTO_TEST_CASE(external_output_parser) {
  using mfv::verify::parse_external_output;
  const std::vector<std::string> out{"value", "d_x"};
  const auto ok = parse_external_output("# comment\nindex,value,d_x,n_neighbors,cond,status\n1,2.5,-1,7,3,ok\n0,,,4,,singular\n", "o", 2, out);
  BOOST_TEST(ok.values[1][0] == 2.5L);
  BOOST_TEST(ok.values[1][1] == -1.0L);
  BOOST_TEST(ok.cond[1] == 3.0L);
  BOOST_TEST((ok.status[0] == mfv::SolveStatus::singular));
  const auto err = [&](const std::string& text) {
    return message_of([&] { parse_external_output(text, "o", 2, out); });
  };
  BOOST_TEST(err("") == "o:1: empty output (no header)");
  BOOST_TEST(err("index,value,status\n") == "o:1: header: no 'd_x' column (the scheme declares it as an output)");
  BOOST_TEST(err("index,value,d_x,status\n0,1,2,ok\n0,1,2,ok\n") == "o:3: particle 0 appears twice");
  BOOST_TEST(err("index,value,d_x,status\n0,1,2,fine\n") == "o:2: column 'status': 'fine' is not ok, singular or ill-conditioned");
  BOOST_TEST(err("index,value,d_x,status\n2,1,2,ok\n") == "o:2: column 'index': '2' is not a particle row 0..1");
  BOOST_TEST(err("index,value,d_x,status\n0,1,ok\n") == "o:2: 3 cells, the header has 4 columns");
  BOOST_TEST(err("index,value,d_x,status\n0,nan,2,ok\n") == "o:2: column 'value': 'nan' is not a finite number (status ok)");
  BOOST_TEST(err("index,value,d_x,status\n0,1,2,ok\n") == "o:2: no row for particle 1 (every particle of the input needs one)");
}

// ---------------------------------------------------------------------------------------------
// Mutants: every mutant is flagged, except the three that are equivalent to their original for
// radial kernels (docs/plugins.md "Mutants"), and no unmutated twin fails.

namespace {

void check_mutants(const std::vector<std::string>& filters) {
  const auto p = mfv::verify::load_plugin(MFV_MUTANTS_PLUGIN);
  BOOST_TEST(p.schemes.size() >= 21u);
  const auto suite = mfv::verify::load_suite(mfv::test::source_path("verify/suites/default.toml"));
  mfv::verify::RunOptions o;
  o.filters = filters;
  const auto s = mfv::verify::run_mutants(suite, p.schemes, "ok-*", o);
  std::fputs(mfv::verify::mutants_report(s).c_str(), stdout);
  const std::vector<std::string> equivalent{"mutant-cspm-b-transposed", "mutant-cspm-wrt-xi", "mutant-cspm-kernel-h-power"};
  BOOST_TEST(s.twins == 6u);
  BOOST_TEST(s.false_alarms == 0u);
  BOOST_TEST(s.mutants >= 21u);
  BOOST_TEST(s.killed == s.mutants - equivalent.size());
  BOOST_TEST(s.unexplained == 0u);
  for (const auto& m : s.outcomes)
    BOOST_TEST_CONTEXT(m.scheme) {
      const bool eq = std::find(equivalent.begin(), equivalent.end(), m.scheme) != equivalent.end();
      if (m.twin || eq) BOOST_TEST(!m.flagged, m.first_failure);
      else BOOST_TEST(m.flagged);
      BOOST_TEST(m.n_checks > 0u);
    }
  BOOST_TEST(mfv::verify::mutants_exit_code(s) == 0);
}

}  // namespace

BOOST_AUTO_TEST_CASE(mutants_on_the_perturbed_and_graded_cases) {
  check_mutants({"*/1d-perturbed/*", "*/2d-perturbed/*", "*/2d-graded/*"});
}

BOOST_AUTO_TEST_CASE(mutants_on_the_default_suite, *boost::unit_test::label("full")) { check_mutants({}); }
