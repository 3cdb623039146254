// A user's scheme is first-class: every check a suite asks of it runs or is reported as skipped
// with its reason; a check the suite asks of one of its own schemes that cannot run fails the
// run (unless the policy is warn); a missing reference file is an error for every kind of
// scheme; stored references of a user's scheme are written by bless and catch a changed value;
// the worst error / tolerance of a failing check is in its message and is > 1.
#define BOOST_TEST_MODULE user_schemes
#include "test_support.hpp"

#include "mfv/core/error.hpp"
#include "mfv/core/file.hpp"
#include "mfv/core/format.hpp"
#include "mfv/kernels/kernel.hpp"
#include "mfv/schemes/scheme.hpp"
#include "mfv/verify/reports/results.hpp"
#include "mfv/verify/runner/runner.hpp"
#include "mfv/verify/schemes/registry.hpp"
#include "mfv/verify/suite/suite.hpp"

#include <nlohmann/json.hpp>

#include <Eigen/Dense>

#include <atomic>
#include <filesystem>
#include <fstream>
#include <functional>
#include <limits>
#include <map>
#include <string>

BOOST_TEST_DONT_PRINT_LOG_VALUE(mfv::verify::CheckStatus)
BOOST_TEST_DONT_PRINT_LOG_VALUE(mfv::verify::Skip)

namespace fs = std::filesystem;
using mfv::verify::CheckStatus;
using mfv::Real;

namespace {

/// A scratch directory, removed at the end.
struct Scratch {
  fs::path path;
  Scratch() {
    path = fs::temp_directory_path() / ("mfv-user-schemes-" + std::to_string(::getpid()) + "-" + std::to_string(counter()++));
    fs::create_directories(path);
  }
  ~Scratch() {
    std::error_code ec;
    fs::remove_all(path, ec);
  }
  static std::atomic<int>& counter() {
    static std::atomic<int> c{0};
    return c;
  }
};

/// A user suite: one small perturbed 2D case, the scheme, and the given checks (TOML text).
std::string write_suite(const Scratch& dir, const std::string& scheme, const std::string& checks) {
  const std::string path = (dir.path / "suite.toml").string();
  std::ofstream(path) << "name = \"mine\"\ntolerances = \"" << mfv::test::source_path("reference/tolerances.toml") << "\"\n"
                      << "[[case]]\nname = \"2d\"\ngenerator = \"lattice\"\ndimension = 2\ncount = 9\ndx = 0.1\n"
                         "perturbation = 0.2\nseed = 5\nkernels = [\"cubic\"]\nsupport_over_dx = 3.2\n"
                      << "[[scheme]]\nname = \"" << scheme << "\"\n"
                      << checks;
  return path;
}

/// cspm under another name, as a C++ scheme; `scale` multiplies its gradient (1: cspm itself).
template <int Dim>
class ScaledCspm final : public mfv::Scheme<Dim, Real> {
 public:
  ScaledCspm(std::string name, const Real* scale) : name_(std::move(name)), scale_(scale), inner_(mfv::make_scheme<Dim, Real>("cspm")) {}
  std::string name() const override { return name_; }
  std::vector<mfv::Output<Dim>> outputs() const override { return inner_->outputs(); }
  int claimed_degree(const mfv::Output<Dim>& a) const override { return inner_->claimed_degree(a); }
  bool piecewise_by_side() const override { return inner_->piecewise_by_side(); }
  int kernel_order() const override { return inner_->kernel_order(); }
  mfv::Diagnostics<Real> evaluate(const mfv::SchemeInput<Dim, Real>& in, std::span<Real> out) const override {
    const auto d = inner_->evaluate(in, out);
    for (std::size_t c = 1; c < out.size(); ++c) out[c] *= *scale_;
    return d;
  }
  mfv::Diagnostics<Real> weights(const mfv::Stencil<Dim, Real>& st, mfv::Weights<Dim, Real>& w) const override {
    const auto d = inner_->weights(st, w);
    for (std::size_t c = 1; c < w.n_outputs; ++c)
      for (std::size_t k = 0; k < w.n_stencil; ++k) w.at(c, k) *= *scale_;
    return d;
  }

 private:
  std::string name_;
  const Real* scale_;
  std::unique_ptr<mfv::Scheme<Dim, Real>> inner_;
};

Real& scale_of_mine() {
  static Real s = 1;
  return s;
}

/// Registers "mine-cspm" (C++, claims cspm's, same_as cspm) once.
void register_mine() {
  if (mfv::verify::known_scheme("mine-cspm")) return;
  mfv::verify::SchemeFactory f;
  f.d1 = [] { return std::make_unique<ScaledCspm<1>>("mine-cspm", &scale_of_mine()); };
  f.d2 = [] { return std::make_unique<ScaledCspm<2>>("mine-cspm", &scale_of_mine()); };
  f.d3 = [] { return std::make_unique<ScaledCspm<3>>("mine-cspm", &scale_of_mine()); };
  f.same_as = "cspm";
  mfv::verify::register_scheme("mine-cspm", f);
}

void register_external(const std::string& name) {
  if (mfv::verify::known_scheme(name)) return;
  mfv::verify::ExternalSpec e;
  e.name = name;
  e.command = MFV_CSPM_EXTERNAL;
  e.claimed_degree = {0, 1};
  e.same_as = "cspm";
  mfv::verify::register_external(e);
}

mfv::verify::RunResult run(const std::string& suite_path, mfv::verify::SkipPolicy policy = mfv::verify::SkipPolicy::fail) {
  const auto suite = mfv::verify::load_suite(suite_path);
  mfv::verify::RunOptions o;
  o.skipped = policy;
  return mfv::verify::run_suite(suite, o);
}

}  // namespace

// An external scheme named by the suite: its moment check cannot run (one call per neighbour);
// it is reported as skipped with the reason, and fails the run under the default policy.
BOOST_AUTO_TEST_CASE(a_check_an_external_cannot_run_fails_the_suite_that_names_it) {
  register_external("ext-cspm");
  const Scratch dir;
  const auto path = write_suite(dir, "ext-cspm", "[[check]]\ntype = \"reproduction\"\n[[check]]\ntype = \"moments\"\n");
  const auto r = run(path);
  std::size_t skipped = 0;
  for (const auto& c : r.checks) {
    if (c.status != CheckStatus::skipped) {
      BOOST_TEST(c.status == CheckStatus::pass, c.id << ": " << c.message);
      continue;
    }
    ++skipped;
    BOOST_TEST(c.type == "moments");
    BOOST_TEST(c.skip == mfv::verify::Skip::cannot_run);
    BOOST_TEST(c.scheme_named_by_suite);
    BOOST_TEST(r.fails_the_run(c));
    BOOST_TEST(c.message.find("one call per neighbour") != std::string::npos, c.message);
  }
  BOOST_TEST(skipped == 1u);
  BOOST_TEST(mfv::verify::exit_code(r) == 1);
  const auto summary = mfv::verify::console_summary(r);
  BOOST_TEST(summary.find("RESULT: FAIL") != std::string::npos, summary);
  BOOST_TEST(summary.find("RESULT: PASS") == std::string::npos);
  const auto j = nlohmann::json::parse(mfv::verify::results_json(r));
  BOOST_TEST(j["counts"]["skipped"].get<int>() == 1);
  BOOST_TEST(j["exit_code"].get<int>() == 1);
  BOOST_TEST(mfv::verify::results_junit(r).find("<failure") != std::string::npos);
  // warn: reported, counted, not failed.
  const auto w = run(path, mfv::verify::SkipPolicy::warn);
  BOOST_TEST(mfv::verify::exit_code(w) == 0);
  BOOST_TEST(w.count(CheckStatus::skipped) == 1u);
  const auto junit = mfv::verify::results_junit(w);
  BOOST_TEST(junit.find("<skipped message=\"cannot-run: ") != std::string::npos, junit);
  BOOST_TEST(mfv::verify::console_summary(w).find("SKIPPED (1 check not run)") != std::string::npos);
}

// The same check for a scheme added from outside (the default suite does not name it): reported
// as skipped, not a failure. Its precision check is skipped too, as not applicable (a scheme of
// one's own computes in its own arithmetic).
BOOST_AUTO_TEST_CASE(a_skip_of_an_added_scheme_is_reported_not_failed) {
  register_external("ext-cspm-added");
  auto suite = mfv::verify::load_suite(mfv::test::source_path("verify/suites/default.toml"));
  mfv::verify::adopt_schemes(suite, {"ext-cspm-added"}, false);
  mfv::verify::RunOptions o;
  o.filters = {"*/2d-perturbed/cubic/*"};
  const auto r = mfv::verify::run_suite(suite, o);
  BOOST_TEST(r.count(CheckStatus::skipped) == 3u);  // moments, precision, the Laplacian (cspm has none)
  BOOST_TEST(r.count(CheckStatus::pass) == 33u);     // its reproduction checks (derivatives, div, curl) and the case's sides check
  BOOST_TEST(mfv::verify::exit_code(r) == 0);
  for (const auto& c : r.checks)
    if (c.status == CheckStatus::skipped) {
      BOOST_TEST((c.type == "moments" ? c.skip == mfv::verify::Skip::cannot_run : c.skip == mfv::verify::Skip::not_applicable));
      BOOST_TEST(!c.scheme_named_by_suite);
      BOOST_TEST(!r.fails_the_run(c));
    }
}

// A missing reference file is an error (exit 2), never a pass, for every kind of scheme.
BOOST_AUTO_TEST_CASE(a_missing_reference_file_is_an_error_for_every_kind) {
  register_mine();
  register_external("ext-cspm-refs");
  for (const std::string scheme : {"cspm", "mine-cspm", "ext-cspm-refs"}) {
    BOOST_TEST_CONTEXT(scheme) {
      const Scratch dir;
      const auto path = write_suite(dir, scheme, "[[check]]\ntype = \"reference\"\nfile = \"missing.json\"\nfield = \"1 + x*y\"\n");
      const auto r = run(path);
      BOOST_TEST(mfv::verify::exit_code(r) == 2);
      BOOST_TEST(r.count(CheckStatus::error) == 1u);
      BOOST_TEST(mfv::verify::console_summary(r).find("RESULT: ERROR") != std::string::npos);
    }
  }
}

// bless writes the references of a user's scheme named by a suite; a run then passes; a changed
// value (the gradient scaled by 1 + 1e-9) fails the reference check, with both numbers.
BOOST_AUTO_TEST_CASE(bless_then_break_a_user_schemes_references) {
  register_mine();
  const Scratch dir;
  const auto path = write_suite(dir, "mine-cspm", "[[check]]\ntype = \"reference\"\nfile = \"refs.json\"\nfield = \"1 + x*y + sin(y)\"\n");
  scale_of_mine() = 1;
  const auto suite = mfv::verify::load_suite(path);
  const auto diff = mfv::verify::bless_references(suite, {}, false);
  BOOST_TEST(diff.find("new file") != std::string::npos, diff);
  BOOST_TEST(fs::exists(dir.path / "refs.json"));
  BOOST_TEST(mfv::verify::exit_code(run(path)) == 0);
  scale_of_mine() = 1 + 1e-9L;
  const auto broken = run(path);
  scale_of_mine() = 1;
  BOOST_TEST(mfv::verify::exit_code(broken) == 1);
  bool found = false;
  for (const auto& c : broken.checks)
    if (c.type == "reference" && c.status == CheckStatus::fail && c.message.find("stored") != std::string::npos) found = true;
  BOOST_TEST(found);
}

// A failing check's worst error / tolerance is over its claimed degrees, failures included: > 1,
// and the number the message prints is the JSON's.
BOOST_AUTO_TEST_CASE(a_failing_checks_worst_ratio_agrees_with_its_message) {
  register_mine();
  const Scratch dir;
  const auto path = write_suite(dir, "mine-cspm", "[[check]]\ntype = \"reproduction\"\n[[check]]\ntype = \"moments\"\n");
  scale_of_mine() = 1.001L;  // the gradient no longer reproduces linear fields
  const auto r = run(path);
  scale_of_mine() = 1;
  const auto j = nlohmann::json::parse(mfv::verify::results_json(r));
  std::size_t failed = 0;
  for (std::size_t k = 0; k < r.checks.size(); ++k) {
    const auto& c = r.checks[k];
    BOOST_TEST_CONTEXT(c.id) {
      BOOST_TEST(j["checks"][k]["worst_error_over_tolerance"].get<double>() == c.worst_ratio);
      if (c.status != CheckStatus::fail) {
        BOOST_TEST(c.worst_ratio <= 1.0);
        continue;
      }
      ++failed;
      BOOST_TEST(c.worst_ratio > 1.0);
      BOOST_TEST(c.message.find("(worst error / tolerance of the class " + mfv::format_significant(c.worst_ratio, 3) + ")") !=
                     std::string::npos,
                 c.message);
    }
  }
  BOOST_TEST(failed > 0u);
}

// An in-process scheme of one's own (C++ here; plugins take the same path) that claims to equal
// no built-in has no continuous form: a decomposition check the suite asks of it is skipped and
// fails the run; with a claimed built-in it runs.
BOOST_AUTO_TEST_CASE(a_decomposition_of_a_scheme_without_a_builtin_is_skipped_and_fails) {
  if (!mfv::verify::known_scheme("mine-unclaimed")) {
    mfv::verify::SchemeFactory f;
    f.d2 = [] { return std::make_unique<ScaledCspm<2>>("mine-unclaimed", &scale_of_mine()); };
    mfv::verify::register_scheme("mine-unclaimed", f);
  }
  register_mine();
  const std::string check = "[[check]]\ntype = \"decomposition\"\nfield = \"1 + x + y\"\nsample = 1\n";
  {
    const Scratch dir;
    const auto r = run(write_suite(dir, "mine-unclaimed", check));
    BOOST_REQUIRE(r.checks.size() == 1u);
    BOOST_TEST(r.checks[0].status == CheckStatus::skipped);
    BOOST_TEST(r.checks[0].skip == mfv::verify::Skip::cannot_run);
    BOOST_TEST(r.checks[0].message.find("claims none") != std::string::npos, r.checks[0].message);
    BOOST_TEST(mfv::verify::exit_code(r) == 1);
  }
  {
    const Scratch dir;
    const auto r = run(write_suite(dir, "mine-cspm", check));
    BOOST_TEST(r.count(CheckStatus::skipped) == 0u);
    BOOST_TEST(r.count(CheckStatus::pass) > 0u);
    for (const auto& c : r.checks) BOOST_TEST(c.status == CheckStatus::pass, c.id << ": " << c.message);
    BOOST_TEST(mfv::verify::exit_code(r) == 0);
  }
}

// A C++ scheme and a subprocess scheme claim a divergence (the [[scheme]] entry's claims): the
// divergence of their first derivatives is judged on vector monomials, the claim of degree 1 holds
// on the jittered lattice and a claim of degree 2 fails naming the column (the plugin's and the
// Laplacians': tests/verify/test_plugins.cpp).
BOOST_AUTO_TEST_CASE(user_schemes_claim_a_divergence) {
  register_mine();
  register_external("ext-cspm");
  for (const std::string name : {"mine-cspm", "ext-cspm"}) {
    const Scratch dir;
    const std::string check = "[[check]]\ntype = \"reproduction\"\noperators = [\"divergence\"]\n";
    const auto ok = run(write_suite(dir, name, "claims = { div = 1 }\n" + check));
    BOOST_TEST(mfv::verify::exit_code(ok) == 0, name);
    std::size_t judged = 0;
    for (const auto& c : ok.checks)
      if (c.derivative == "div" && c.particle_class == "interior-perturbed") {
        ++judged;
        BOOST_TEST(c.claimed == 1);
        BOOST_TEST(c.achieved == 1, name << ": " << c.message);
      }
    BOOST_TEST(judged == 1u, name);
    const auto strong = run(write_suite(dir, name, "claims = { div = 2 }\n" + check));
    BOOST_TEST(mfv::verify::exit_code(strong) == 1, name);
    bool named = false;
    for (const auto& c : strong.checks)
      named = named || (c.status == CheckStatus::fail && c.message.find(name + " 2D interior-perturbed div: reproduces degree 1, claims 2") == 0);
    BOOST_TEST(named, name);
  }
}

namespace {

/// CSPM computed in double on the protocol's arrays, as an in-process scheme would (the Python
/// module's callables are such schemes): the Shepard value and the corrected gradient, by brute
/// force over all pairs. `correct` false drops the correction (the plain SPH gradient of the
/// difference), which reproduces no linear field at a boundary.
mfv::verify::ExternalValues cspm_in_process(const mfv::verify::InProcessCall& c, bool correct) {
  const int d = c.dimension;
  const auto kernel = mfv::Kernel::from_name(c.kernel);
  mfv::verify::ExternalValues v;
  v.values.assign(c.n, std::vector<Real>(c.outputs.size(), 0));
  v.cond.assign(c.n, 1);
  v.status.assign(c.n, mfv::SolveStatus::ok);
  for (std::size_t i = 0; i < c.n; ++i) {
    double num = 0, den = 0, b[3][3] = {}, rhs[3] = {};
    for (std::size_t j = 0; j < c.n; ++j) {
      mfv::Vec<3, double> r = mfv::Vec<3, double>::Zero();
      for (int a = 0; a < d; ++a) r[a] = c.x[j * d + a] - c.x[i * d + a];
      std::vector<double> w;
      if (d == 1) w = kernel.derivatives<1, double>(r.head<1>(), c.h_uniform, 1);
      else if (d == 2) w = kernel.derivatives<2, double>(r.head<2>(), c.h_uniform, 1);
      else w = kernel.derivatives<3, double>(r, c.h_uniform, 1);
      num += c.volume[j] * c.f[j] * w[0];
      den += c.volume[j] * w[0];
      for (int a = 0; a < d; ++a) {
        rhs[a] += c.volume[j] * (c.f[j] - c.f[i]) * w[1 + a];
        for (int e = 0; e < d; ++e) b[a][e] += c.volume[j] * w[1 + a] * r[e];
      }
    }
    v.values[i][0] = num / den;
    Eigen::Matrix3d m = Eigen::Matrix3d::Identity();
    Eigen::Vector3d g(rhs[0], rhs[1], rhs[2]);
    for (int a = 0; a < d; ++a)
      for (int e = 0; e < d; ++e) m(a, e) = b[a][e];
    const Eigen::Vector3d grad = correct ? Eigen::Vector3d(m.lu().solve(g)) : g;
    for (int a = 0; a < d; ++a) v.values[i][1 + static_cast<std::size_t>(a)] = grad[a];
  }
  return v;
}

void register_in_process(const std::string& name, std::function<mfv::verify::ExternalValues(const mfv::verify::InProcessCall&)> f) {
  mfv::verify::unregister_external(name);
  mfv::verify::ExternalSpec e;
  e.name = name;
  e.command = "in-process " + name;
  e.claimed_degree = {0, 1};
  e.same_as = "cspm";
  e.in_process = std::move(f);
  mfv::verify::register_external(e);
}

mfv::verify::RunResult run_added(const std::string& name, const std::string& filter) {
  auto suite = mfv::verify::load_suite(mfv::test::source_path("verify/suites/default.toml"));
  mfv::verify::adopt_schemes(suite, {name}, false);
  mfv::verify::RunOptions o;
  o.filters = {filter};
  return mfv::verify::run_suite(suite, o);
}

/// Each check's id with the scheme's name taken out, and its status: of the moment checks alone
/// with `moments`, else of the others.
std::map<std::string, CheckStatus> verdicts(const mfv::verify::RunResult& r, const std::string& name, bool moments = false) {
  std::map<std::string, CheckStatus> out;
  for (const auto& c : r.checks) {
    if ((c.type == "moments") != moments) continue;
    std::string id = c.id;
    if (const auto at = id.find(name); at != std::string::npos) id.replace(at, name.size(), "SCHEME");
    out[id] = c.status;
  }
  return out;
}

}  // namespace

// An in-process scheme is an external scheme without the process: the same checks, the same
// verdicts as the subprocess route on the same scheme (examples/external/cspm_external.cpp), and
// a broken one fails; what it throws or returns wrongly is a check error naming scheme and case.
// It also gets the moment check (probes on the stencils), with the built-in cspm's verdicts.
BOOST_AUTO_TEST_CASE(an_in_process_scheme_gets_the_checks_and_verdicts_of_an_external_one) {
  register_external("ext-cspm");
  register_in_process("inproc-cspm", [](const mfv::verify::InProcessCall& c) { return cspm_in_process(c, true); });
  const std::string filter = "*/2d-perturbed/cubic/*";
  const auto sub = run_added("ext-cspm", filter), in = run_added("inproc-cspm", filter);
  BOOST_TEST(sub.checks.size() > 10u);
  BOOST_TEST((verdicts(sub, "ext-cspm") == verdicts(in, "inproc-cspm")));
  const auto moments = verdicts(in, "inproc-cspm", true);
  BOOST_TEST(moments.size() == 12u);  // interior-perturbed, boundary, corner, interface x (value, d_x, d_y)
  for (const auto& [id, status] : verdicts(sub, "ext-cspm", true)) BOOST_TEST((status == CheckStatus::skipped), id);
  {
    auto suite = mfv::verify::load_suite(mfv::test::source_path("verify/suites/default.toml"));
    mfv::verify::RunOptions o;
    o.filters = {"moments/2d-perturbed/cubic/cspm/*"};
    const auto builtin = mfv::verify::run_suite(suite, o);
    BOOST_TEST((verdicts(builtin, "cspm", true) == moments));
    for (const auto& c : builtin.checks)
      for (const auto& d : in.checks)
        if (d.type == "moments" && d.particle_class == c.particle_class && d.derivative == c.derivative)
          BOOST_TEST(d.achieved == c.achieved, d.id);
  }
  BOOST_TEST(in.count(CheckStatus::fail) == 0u);
  BOOST_TEST(in.count(CheckStatus::error) == 0u);
  std::size_t same_as = 0;
  for (const auto& c : in.checks) same_as += c.type == "same-as" && c.status == CheckStatus::pass;
  BOOST_TEST(same_as > 0u);  // equal to the built-in cspm to double's round-off

  register_in_process("inproc-broken", [](const mfv::verify::InProcessCall& c) { return cspm_in_process(c, false); });
  const auto broken = run_added("inproc-broken", filter);
  bool boundary_fails = false, moments_fail = false;
  for (const auto& c : broken.checks) {
    boundary_fails = boundary_fails || (c.type == "reproduction" && c.particle_class == "boundary" && c.status == CheckStatus::fail);
    moments_fail = moments_fail || (c.type == "moments" && c.derivative == "d_x" && c.status == CheckStatus::fail);
  }
  BOOST_TEST(boundary_fails);
  BOOST_TEST(moments_fail);

  register_in_process("inproc-throws", [](const mfv::verify::InProcessCall&) -> mfv::verify::ExternalValues {
    throw mfv::InputError("ValueError: operands could not be broadcast together");
  });
  register_in_process("inproc-nan", [](const mfv::verify::InProcessCall& c) {
    auto v = cspm_in_process(c, true);
    v.values[3][1] = std::numeric_limits<Real>::quiet_NaN();
    return v;
  });
  for (const std::string name : {"inproc-throws", "inproc-nan"}) {
    const auto bad = run_added(name, filter);
    BOOST_TEST(bad.count(CheckStatus::error) > 0u, name);
    bool named = false;
    for (const auto& c : bad.checks)
      if (c.status == CheckStatus::error)
        named = named || (c.message.find("scheme '" + name + "' (") != std::string::npos &&
                          c.message.find("2d-perturbed") != std::string::npos &&
                          c.message.find(name == "inproc-nan" ? "output 'd_x' at particle 3: nan is not a finite number (status ok)"
                                                              : "ValueError: operands could not be broadcast together") != std::string::npos);
    BOOST_TEST(named, name);
  }
  for (const std::string name : {"inproc-cspm", "inproc-broken", "inproc-throws", "inproc-nan"}) {
    mfv::verify::unregister_external(name);
    BOOST_TEST(!mfv::verify::known_scheme(name));
  }
}
