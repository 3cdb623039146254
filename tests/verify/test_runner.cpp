// The verification runner: suite validation, the checks' verdicts (including claims that are
// too strong or too weak, canaries that are or are not caught, tampered references), outputs,
// rerun of failed checks, determinism across thread counts, a task's results as bytes between ranks.
#define BOOST_TEST_MODULE runner
#include "test_support.hpp"

#include "mfv/core/error.hpp"
#include "mfv/core/file.hpp"
#include "mfv/core/sha256.hpp"
#include "mfv/verify/references/reference_file.hpp"
#include "mfv/verify/reports/results.hpp"
#include "mfv/verify/runner/runner.hpp"
#include "spread.hpp"  // the runner's own (verify/runner/src)

#include <fmt/format.h>
#include <nlohmann/json.hpp>
#include <omp.h>

#include <cmath>
#include <filesystem>
#include <map>
#include <set>

namespace {

namespace fs = std::filesystem;
using mfv::verify::CheckStatus;

/// A scratch directory with a suite file; the tolerance policy is the project's.
struct Scratch {
  fs::path dir;
  Scratch() : dir(fs::temp_directory_path() / ("mfv_runner_" + std::to_string(::getpid()))) { fs::create_directories(dir); }
  ~Scratch() { fs::remove_all(dir); }
  std::string suite(const std::string& body, const std::string& name = "suite.toml") const {
    const std::string text = "name = \"t\"\ntolerances = \"" + mfv::test::source_path("reference/tolerances.toml") + "\"\n" + body;
    const auto path = (dir / name).string();
    mfv::write_file_atomically(path, text);
    return path;
  }
};

const std::string kCase1d = R"(
[[case]]
name = "p1"
generator = "lattice"
dimension = 1
count = 30
dx = 0.1
perturbation = 0.2
seed = 3
interface = { type = "halfspace", normal = [1], offset = 2.05 }
kernels = ["cubic"]
support_over_dx = 3.2
)";

const std::string kCase2d = R"(
[[case]]
name = "p2"
generator = "lattice"
dimension = 2
count = 12
dx = 0.1
perturbation = 0.2
seed = 4
interface = { type = "halfspace", normal = [1, 0], offset = 0.75 }
kernels = ["cubic"]
support_over_dx = 3.2
)";

std::string scheme(const std::string& name, const std::string& extra = "") {
  return "\n[[scheme]]\nname = \"" + name + "\"\n" + extra;
}

mfv::verify::RunResult run(const std::string& path) { return mfv::verify::run_suite(mfv::verify::load_suite(path), {}); }

void expect_suite_error(const Scratch& s, const std::string& body, const std::string& what) {
  const auto path = s.suite(body, "bad.toml");
  try {
    mfv::verify::load_suite(path);
  } catch (const mfv::InputError& e) {
    BOOST_TEST_CONTEXT(e.what()) BOOST_TEST(std::string(e.what()).find(what) != std::string::npos);
    return;
  }
  BOOST_ERROR("accepted a bad suite, expected: " << what);
}

}  // namespace

BOOST_AUTO_TEST_CASE(suite_validation) {
  Scratch s;
  const std::string check = "\n[[check]]\ntype = \"reproduction\"\n";
  expect_suite_error(s, "bogus = 1\n" + kCase1d + scheme("rsph1") + check, "bad.toml:3: suite: unknown key 'bogus' (allowed: name, description, tolerances, case, scheme, check)");
  expect_suite_error(s, kCase1d + scheme("rsph1") + check + "bogus = 1\n", "check 1: unknown key 'bogus' (allowed: type, cases,");
  expect_suite_error(s, "[[case]]\nname = \"a\"\ngenerator = \"lattice\"\ndimension = 1\ncount = 4\ndx = 0.1\nkernels = [\"cubic\"]\nh = 0.1\ncont = 3\n" + check,
                     "case 'a': unknown key 'cont'");
  expect_suite_error(s, "[[case]]\nname = \"a\"\ngenerator = \"lattice\"\ndimension = 1\ncount = 4\ndx = 0.1\nkernels = [\"gauss\"]\nh = 0.1\n" + check,
                     "bad.toml:9: case 'a': key 'kernels': unknown kernel 'gauss'");
  expect_suite_error(s, "[[case]]\nname = \"a\"\ngenerator = \"lattice\"\ndimension = 1\ncount = 4\ndx = \"x\"\nkernels = [\"cubic\"]\nh = 0.1\n" + check,
                     "case 'a': key 'dx': expected a number");
  expect_suite_error(s, "[[case]]\nname = \"a\"\ngenerator = \"lattice\"\ndimension = 1\ncount = 4\ndx = 0.1\nkernels = [\"cubic\"]\n" + check,
                     "give exactly one of 'h', 'h_over_dx', 'support_over_dx'");
  expect_suite_error(s, kCase1d + kCase1d + check, "key 'name': duplicate case name");
  expect_suite_error(s, kCase1d + scheme("rsph9") + check, "scheme 1: key 'name': unknown scheme 'rsph9'");
  expect_suite_error(s, kCase1d + "\n[[check]]\ntype = \"magic\"\n", "unknown check type 'magic'");
  expect_suite_error(s, kCase1d + "\n[[check]]\ntype = \"reference\"\nfield = \"x\"\n", "key 'file': missing (required for a reference check)");
  expect_suite_error(s, kCase1d + "\n[[check\ntype = 1\n", "TOML syntax error");
  expect_suite_error(s, "[[case]]\nname = \"a\"\nfile = \"nowhere.csv\"\nkernels = [\"cubic\"]\nh = 1\n" + check, "key 'file': no such file:");
  expect_suite_error(s, kCase1d, "the suite has no [[check]]");
}

BOOST_AUTO_TEST_CASE(missing_tolerance_policy) {
  Scratch s;
  const auto path = (s.dir / "t.toml").string();
  mfv::write_file_atomically(path, "name = \"t\"\ntolerances = \"nope.toml\"\n");
  BOOST_CHECK_EXCEPTION(mfv::verify::load_suite(path), mfv::InputError,
                        [](const mfv::InputError& e) { return std::string(e.what()).find("nope.toml: cannot read") != std::string::npos; });
}

// Built-in claims pass; a claim that is too strong fails and names scheme, class, derivative and
// degree; a claim that is too weak passes and is reported as better than claimed.
BOOST_AUTO_TEST_CASE(claims_are_checked_both_ways) {
  Scratch s;
  const auto ok = run(s.suite(kCase2d + scheme("rdsph1") + "\n[[check]]\ntype = \"reproduction\"\n"));
  BOOST_TEST(mfv::verify::exit_code(ok) == 0);
  BOOST_TEST(ok.checks.size() > 10u);
  const auto strong = run(s.suite(kCase2d + scheme("rsph1", "claims = { d_x = 2 }\n") + "\n[[check]]\ntype = \"reproduction\"\n"));
  BOOST_TEST(mfv::verify::exit_code(strong) == 1);
  bool named = false;
  for (const auto& c : strong.checks)
    if (c.status == CheckStatus::fail) {
      BOOST_TEST(c.derivative == "d_x");
      BOOST_TEST(c.claimed == 2);
      BOOST_TEST(c.achieved == 1);
      named = named || c.message.find("rsph1 2D interior-perturbed d_x: reproduces degree 1, claims 2") != std::string::npos;
    }
  BOOST_TEST(named);
  const auto weak = run(s.suite(kCase2d + scheme("rsph2", "claims = { value = 1 }\n") + "\n[[check]]\ntype = \"reproduction\"\n"));
  BOOST_TEST(mfv::verify::exit_code(weak) == 0);
  std::size_t better = 0;
  for (const auto& c : weak.checks) better += c.better && c.derivative == "value";
  BOOST_TEST(better > 0u);
  // At interface particles rsph2 claims nothing (a jump field); claiming piecewise makes it fail.
  const auto piecewise = run(s.suite(kCase2d + scheme("rsph2", "piecewise = true\n") + "\n[[check]]\ntype = \"reproduction\"\n"));
  BOOST_TEST(mfv::verify::exit_code(piecewise) == 1);
  for (const auto& c : piecewise.checks)
    if (c.status == CheckStatus::fail) BOOST_TEST(c.particle_class == "interface");
}

// The operators' columns are judged on vector monomials with claims per column: the moment
// schemes' Laplacian (trace), divergence and curl keep their derivatives' claims, Brookshaw's
// Laplacian reproduces constants only on perturbed particles, and a claim too strong for a column
// fails naming it. A claim on a column of an operator the scheme lacks is an error.
BOOST_AUTO_TEST_CASE(operator_claims_are_checked) {
  Scratch s;
  const std::string ops = "\n[[check]]\ntype = \"reproduction\"\noperators = [\"laplacian\", \"divergence\", \"curl\"]\n";
  const auto ok = run(s.suite(kCase2d + scheme("rsph2") + scheme("cspm") + scheme("brookshaw") + scheme("fatehi-manzari") + ops));
  BOOST_TEST(mfv::verify::exit_code(ok) == 0);
  std::map<std::string, int> achieved;  // scheme/column at the perturbed interior
  std::size_t skipped = 0;
  for (const auto& c : ok.checks) {
    if (c.status == CheckStatus::skipped) ++skipped;
    if (c.particle_class == "interior-perturbed") achieved[c.scheme + "/" + c.derivative] = c.achieved;
  }
  BOOST_TEST(skipped == 5u);  // cspm: no Laplacian; brookshaw, fatehi-manzari: no divergence, no curl
  BOOST_TEST(achieved["rsph2/lap"] >= 2);
  BOOST_TEST(achieved["rsph2/div"] >= 2);
  BOOST_TEST(achieved["rsph2/curl"] >= 2);
  BOOST_TEST(achieved["cspm/div"] == 1);
  BOOST_TEST(achieved["cspm/curl"] == 1);
  BOOST_TEST(achieved["brookshaw/lap"] == 0);
  BOOST_TEST(achieved["fatehi-manzari/lap"] == 2);
  BOOST_TEST(achieved.count("cspm/d_x") == 0u);  // the derivatives are not in the check

  const auto strong = run(s.suite(kCase2d + scheme("cspm", "claims = { div = 2 }\n") + ops));
  BOOST_TEST(mfv::verify::exit_code(strong) == 1);
  bool named = false;
  for (const auto& c : strong.checks)
    if (c.status == CheckStatus::fail) {
      BOOST_TEST(c.derivative == "div");
      named = named || c.message.find("cspm 2D interior-perturbed div: reproduces degree 1, claims 2") != std::string::npos;
    }
  BOOST_TEST(named);
  const auto lap = run(s.suite(kCase2d + scheme("brookshaw", "claims = { lap = 1 }\n") + ops));
  BOOST_TEST(mfv::verify::exit_code(lap) == 1);

  const auto lacking = run(s.suite(kCase2d + scheme("brookshaw", "claims = { div = 0 }\n") + ops));
  BOOST_TEST(mfv::verify::exit_code(lacking) == 2);
  bool error = false;
  for (const auto& c : lacking.checks)
    error = error || (c.status == CheckStatus::error &&
                      c.message.find("scheme 'brookshaw' claims div = 0, but scheme brookshaw does not offer the divergence") == 0);
  BOOST_TEST(error);
  expect_suite_error(s, kCase2d + scheme("cspm") + "\n[[check]]\ntype = \"reproduction\"\noperators = [\"gradiant\"]\n",
                     "check 1: key 'operators': unknown operator 'gradiant'");
}

// Conservation and summation by parts from the weights: sph-sym's gradient conserves and is the
// negative adjoint of sph's divergence (claimed, holds to round-off); sph's and cspm's do not (a
// property, not a failure), and claiming it for cspm fails. The canary using the particle's own
// volume in sph-sym is caught where the volumes differ (a graded lattice).
BOOST_AUTO_TEST_CASE(conservation_and_adjoint) {
  Scratch s;
  const std::string graded = R"(
[[case]]
name = "g2"
generator = "lattice"
dimension = 2
count = 10
dx = 0.1
grading = 1.04
perturbation = 0.1
seed = 5
kernels = ["cubic"]
support_over_dx = 3.2
)";
  const std::string checks = "\n[[check]]\ntype = \"conservation\"\n\n[[check]]\ntype = \"adjoint\"\n";
  const auto ok = run(s.suite(graded + scheme("sph-sym") + scheme("sph") + scheme("cspm") + checks));
  BOOST_TEST(mfv::verify::exit_code(ok) == 0);
  std::map<std::string, const mfv::verify::CheckResult*> by_id;
  for (const auto& c : ok.checks) by_id[c.id] = &c;
  BOOST_REQUIRE(by_id.size() == 6u);
  for (const std::string type : {"conservation", "adjoint"}) {
    const auto* sym = by_id.at(type + "/g2/cubic/sph-sym");
    BOOST_TEST_CONTEXT(sym->message) {
      BOOST_TEST(sym->achieved == 1);
      BOOST_TEST(sym->claimed == 1);
      BOOST_TEST(sym->worst_ratio < 0.1);  // a few eps of the sums' scale
    }
    for (const std::string other : {"sph", "cspm"}) {
      const auto* c = by_id.at(type + "/g2/cubic/" + other);
      BOOST_TEST_CONTEXT(c->message) {
        BOOST_TEST((c->status == CheckStatus::pass));
        BOOST_TEST(c->achieved == 0);
        BOOST_TEST(c->worst_ratio > 1e6);
      }
    }
  }
  BOOST_TEST(by_id.at("adjoint/g2/cubic/sph-sym")->message.find("with the divergence of sph") != std::string::npos);
  const auto claimed = run(s.suite(graded + scheme("cspm", "conservative = true\nadjoint = \"cspm\"\n") + checks));
  BOOST_TEST(mfv::verify::exit_code(claimed) == 1);
  BOOST_TEST(claimed.count(CheckStatus::fail) == 2u);
  const auto canary = run(s.suite(graded + "\n[[check]]\ntype = \"canary\"\ncanary = \"sph-sym-own-volume\"\n"));
  BOOST_TEST(mfv::verify::exit_code(canary) == 0);
  BOOST_TEST(canary.checks.front().message.find("caught") == 0);
  expect_suite_error(s, graded + scheme("cspm", "adjoint = \"nope\"\n") + checks, "key 'adjoint': unknown scheme 'nope'");
}

// A periodic case: every particle interior (the search wraps through images), sph-sym's sums
// telescope over the images as over the originals, a monomial seen across the seam is reproduced
// at the claims, the pair-symmetry canary is still caught; the errors of a periodic case name it.
BOOST_AUTO_TEST_CASE(periodic_cases) {
  Scratch s;
  const std::string periodic = R"(
[[case]]
name = "p2"
generator = "lattice"
dimension = 2
count = 10
dx = 0.1
perturbation = 0.2
seed = 5
periodic = ["x", "y"]
kernels = ["cubic"]
support_over_dx = 3.2
)";
  const std::string checks = "\n[[check]]\ntype = \"conservation\"\n\n[[check]]\ntype = \"adjoint\"\n\n[[check]]\n"
                             "type = \"reproduction\"\noperators = [\"derivatives\", \"divergence\"]\n";
  const auto ok = run(s.suite(periodic + scheme("sph-sym") + scheme("rsph2") + checks));
  BOOST_TEST(mfv::verify::exit_code(ok) == 0);
  std::map<std::string, const mfv::verify::CheckResult*> by_id;
  for (const auto& c : ok.checks) by_id[c.id] = &c;
  for (const std::string type : {"conservation", "adjoint"}) {
    const auto* sym = by_id.at(type + "/p2/cubic/sph-sym");
    BOOST_TEST_CONTEXT(sym->message) {
      BOOST_TEST(sym->achieved == 1);
      BOOST_TEST(sym->worst_ratio < 0.1);
      BOOST_TEST(sym->n_particles == 100u);  // the originals, not their images
    }
  }
  std::size_t reproduction = 0;
  for (const auto& c : ok.checks)
    if (c.type == "reproduction" && c.scheme == "rsph2" && c.status == CheckStatus::pass) {
      ++reproduction;
      BOOST_TEST(c.particle_class == "interior-perturbed");  // no boundary on a periodic box
      BOOST_TEST(c.achieved >= 2);
    }
  BOOST_TEST(reproduction > 0u);
  // The canary (V_i for V_j) is invisible where all volumes are equal, as on this lattice, and
  // caught on a periodic file case of unequal volumes.
  const std::string canary_check = "\n[[check]]\ntype = \"canary\"\ncanary = \"sph-sym-own-volume\"\n";
  BOOST_TEST(mfv::verify::exit_code(run(s.suite(periodic + canary_check))) == 1);
  std::string csv = "x,y,volume\n";
  for (int i = 0; i < 10; ++i)
    for (int j = 0; j < 10; ++j)
      csv += fmt::format("{},{},{}\n", (i + 0.5 + 0.2 * std::sin(7 * i + 3 * j)) / 10, (j + 0.5 + 0.2 * std::cos(5 * i + 2 * j)) / 10,
                         0.01 * (1 + 0.3 * std::sin(i + 2 * j)));
  mfv::write_file_atomically((s.dir / "p.csv").string(), csv);
  const std::string file_case = "\n[[case]]\nname = \"pf\"\nfile = \"p.csv\"\nperiodic = \"x=0:1,y=0:1\"\nkernels = [\"cubic\"]\nh = 0.16\n";
  const auto canary = run(s.suite(file_case + canary_check));
  BOOST_TEST(mfv::verify::exit_code(canary) == 0);
  BOOST_TEST(canary.checks.front().message.find("caught") == 0);
  const auto own = run(s.suite(file_case + scheme("sph-sym") + checks));
  BOOST_TEST(mfv::verify::exit_code(own) == 0);
  std::string outside = file_case;
  outside.replace(outside.find("x=0:1"), 5, "x=0:0.9");
  const auto bad = run(s.suite(outside + scheme("sph-sym") + checks));
  BOOST_TEST(mfv::verify::exit_code(bad) == 2);
  BOOST_TEST(bad.checks.front().message.find("lies outside the periodic box") != std::string::npos);
  std::string graded = periodic;
  graded.replace(graded.find("seed = 5"), 8, "grading = 1.1");
  expect_suite_error(s, graded + scheme("sph-sym") + checks, "key 'periodic': a graded lattice is not periodic");
  std::string iface = periodic + "interface = { type = \"halfspace\", normal = [1, 0], offset = 0.55 }\n";
  expect_suite_error(s, iface + scheme("sph-sym") + checks, "key 'periodic': not with an interface");
}

// Per-particle h: a case with h_modes becomes one case per mode (NAME.MODE); the moment schemes
// keep their claims in each; sph-sym's conservation and summation by parts are claimed (and
// hold) only with a symmetric pair kernel (mean, average), a property with gather and scatter,
// where they fail; the h-slip canary is caught with per-particle h and missed with one h.
BOOST_AUTO_TEST_CASE(variable_h_cases) {
  Scratch s;
  const std::string graded = R"(
[[case]]
name = "v2"
generator = "lattice"
dimension = 2
count = 10
dx = 0.1
grading = 1.06
perturbation = 0.15
seed = 7
h_per_particle = true
h_modes = ["gather", "scatter", "mean", "average"]
kernels = ["cubic"]
support_over_dx = 3.2
)";
  const std::string checks = "\n[[check]]\ntype = \"conservation\"\n\n[[check]]\ntype = \"adjoint\"\n\n[[check]]\n"
                             "type = \"reproduction\"\n";
  const auto ok = run(s.suite(graded + scheme("sph-sym") + scheme("rsph2") + scheme("cspm") + checks));
  BOOST_TEST(mfv::verify::exit_code(ok) == 0);
  std::map<std::string, const mfv::verify::CheckResult*> by_id;
  std::set<std::string> cases;
  for (const auto& c : ok.checks) by_id[c.id] = &c, cases.insert(c.case_name);
  BOOST_TEST((cases == std::set<std::string>{"v2.gather", "v2.scatter", "v2.mean", "v2.average"}));
  for (const std::string mode : {"gather", "scatter", "mean", "average"})
    for (const std::string type : {"conservation", "adjoint"}) {
      const auto* sym = by_id.at(type + "/v2." + mode + "/cubic/sph-sym");
      const bool symmetric = mode == "mean" || mode == "average";
      BOOST_TEST_CONTEXT(mode << " " << sym->message) {
        BOOST_TEST(sym->claimed == (symmetric ? 1 : 0));
        BOOST_TEST(sym->achieved == (symmetric ? 1 : 0));
        if (symmetric) BOOST_TEST(sym->worst_ratio < 0.1);
      }
    }
  std::size_t reproduced = 0;
  for (const auto& c : ok.checks)
    if (c.type == "reproduction" && c.scheme == "rsph2" && c.status == CheckStatus::pass && c.n_particles > 0) {
      BOOST_TEST(c.achieved >= 2);
      ++reproduced;
    }
  BOOST_TEST(reproduced >= 4u * 6u * 2u);  // 4 modes, 6 outputs, at least 2 classes
  const std::string canary = "\n[[check]]\ntype = \"canary\"\ncanary = \"cspm-h-slip\"\n";
  BOOST_TEST(mfv::verify::exit_code(run(s.suite(graded + canary))) == 0);
  std::string one_h = graded;
  for (const std::string line : {"h_per_particle = true\n", "h_modes = [\"gather\", \"scatter\", \"mean\", \"average\"]\n"})
    one_h.erase(one_h.find(line), line.size());
  BOOST_TEST(mfv::verify::exit_code(run(s.suite(one_h + canary))) == 1);
  std::string bad = graded;
  bad.replace(bad.find("\"mean\""), 6, "\"median\"");
  expect_suite_error(s, bad + checks, "key 'h_modes': h_modes: unknown h mode 'median' (expected gather, scatter, mean or average)");
  std::string absolute = graded;
  absolute.replace(absolute.find("support_over_dx = 3.2"), 21, "h = 0.1");
  expect_suite_error(s, absolute + checks, "key 'h_per_particle': on a lattice h_j = h_over_dx V_j^(1/d)");
}

// Wall particles: neighbours, never judged (a class's particle count is of fluid particles only);
// the fluid particles whose support holds one are near-wall, where the built-ins keep their claims
// (the walls carry the test fields' own values); conservation is not applicable with walls.
BOOST_AUTO_TEST_CASE(wall_cases) {
  Scratch s;
  const std::string box = R"(
[[case]]
name = "w2"
generator = "lattice"
dimension = 2
count = 8
dx = 0.1
perturbation = 0.15
seed = 3
walls = 2
kernels = ["cubic"]
support_over_dx = 2.0

[[case]]
name = "c2"
generator = "circle"
dimension = 2
radius = 0.45
dx = 0.1
walls = 2
kernels = ["cubic"]
support_over_dx = 2.0
)";
  const auto r = run(s.suite(box + scheme("rsph2") + scheme("sph-sym") + "\n[[check]]\ntype = \"reproduction\"\n\n[[check]]\n"
                                   "type = \"conservation\"\n"));
  BOOST_TEST(mfv::verify::exit_code(r) == 0);
  std::map<std::string, std::size_t> particles;  // class -> particles, w2, rsph2, value
  std::size_t near_wall = 0;
  for (const auto& c : r.checks) {
    if (c.type == "reproduction" && c.case_name == "w2" && c.scheme == "rsph2" && c.derivative == "value")
      particles[c.particle_class] = c.n_particles;
    if (c.type == "reproduction" && c.scheme == "rsph2" && c.particle_class == "near-wall" && c.status == CheckStatus::pass) {
      BOOST_TEST(c.achieved >= 2);
      ++near_wall;
    }
    if (c.type == "conservation") BOOST_TEST((c.status == CheckStatus::skipped));
  }
  BOOST_TEST(near_wall >= 2u * 6u);  // both cases, every output
  std::size_t total = 0;
  for (const auto& [cls, n] : particles) total += n;
  BOOST_TEST(total == 64u);  // the 8 x 8 fluid particles, none of the 80 walls
  BOOST_TEST(particles.count("wall") == 0u);
  BOOST_TEST(particles["near-wall"] > 0u);
}

// A canary passes only when the broken scheme is caught; one that cannot be caught where it is
// run (no cross term in 1D) makes the suite fail.
BOOST_AUTO_TEST_CASE(canaries) {
  Scratch s;
  const auto caught = run(s.suite(kCase2d + "\n[[check]]\ntype = \"canary\"\ncanary = \"rsph2-no-cross-term\"\n"));
  BOOST_TEST(mfv::verify::exit_code(caught) == 0);
  BOOST_TEST(caught.checks.size() == 1u);
  BOOST_TEST(caught.checks[0].message.find("caught") == 0);
  const auto missed = run(s.suite(kCase1d + "\n[[check]]\ntype = \"canary\"\ncanary = \"rsph2-no-cross-term\"\n"));
  BOOST_TEST(mfv::verify::exit_code(missed) == 1);
  BOOST_TEST(missed.checks[0].message.find("was NOT caught") != std::string::npos);
}

// The moment conditions of probed weights hold for the built-ins and fail for a broken scheme.
BOOST_AUTO_TEST_CASE(moment_conditions) {
  Scratch s;
  const auto ok = run(s.suite(kCase2d + scheme("dsph") + scheme("rdsph2") + "\n[[check]]\ntype = \"moments\"\nsample = 2\n"));
  BOOST_TEST(mfv::verify::exit_code(ok) == 0);
  std::size_t interface = 0;
  for (const auto& c : ok.checks) interface += c.particle_class == "interface";
  BOOST_TEST(interface > 0u);
}

// Stored references: bless writes them; a value changed by more than its tolerance fails with
// stored, computed, difference and tolerance; bless restores it and shows the diff; a missing
// file is an error, not a pass.
BOOST_AUTO_TEST_CASE(references) {
  Scratch s;
  const std::string ref = (s.dir / "ref.json").string();
  const auto path = s.suite(kCase1d + scheme("rdsph2") +
                            "\n[[check]]\ntype = \"reference\"\nfield = { \"0\" = \"x^3\", \"1\" = \"2 - x\" }\nsample = 1\nfile = \"ref.json\"\n");
  const auto suite = mfv::verify::load_suite(path);
  const auto missing = mfv::verify::run_suite(suite, {});
  BOOST_TEST(mfv::verify::exit_code(missing) == 2);
  BOOST_TEST(missing.checks.back().message.find("ref.json: cannot read") != std::string::npos);
  const auto dry = mfv::verify::bless_references(suite, {}, true);
  BOOST_TEST(!fs::exists(ref));
  BOOST_TEST(dry.find("new file") != std::string::npos);
  mfv::verify::bless_references(suite, {}, false);
  BOOST_TEST(fs::exists(ref));
  BOOST_TEST(mfv::verify::exit_code(mfv::verify::run_suite(suite, {})) == 0);
  // Tamper with one value.
  auto file = mfv::verify::read_reference_file(ref);
  BOOST_TEST(file.long_double_digits == std::numeric_limits<long double>::digits);
  auto& e = file.entries.front();
  const long double original = e.value;
  e.value += 1000 * e.tolerance + 1e-12L;
  mfv::verify::write_reference_file(ref, file);
  const auto tampered = mfv::verify::run_suite(suite, {});
  BOOST_TEST(mfv::verify::exit_code(tampered) == 1);
  bool described = false;
  for (const auto& c : tampered.checks)
    if (c.status == CheckStatus::fail)
      described = c.message.find(e.id + ": stored ") == 0 && c.message.find(", computed ") != std::string::npos &&
                  c.message.find(", difference ") != std::string::npos && c.message.find(", tolerance ") != std::string::npos;
  BOOST_TEST(described);
  const auto diff = mfv::verify::bless_references(suite, {}, false);
  BOOST_TEST(diff.find("1 changed") != std::string::npos);
  BOOST_TEST(diff.find("ABOVE tolerance") != std::string::npos);
  BOOST_TEST(mfv::verify::read_reference_file(ref).entries.front().value == original);
  BOOST_TEST(mfv::verify::exit_code(mfv::verify::run_suite(suite, {})) == 0);
  // Only a stored tolerance differs (a changed policy): bless writes the file, left alone after.
  {
    auto stale = mfv::verify::read_reference_file(ref);
    const long double fresh_tolerance = stale.entries.front().tolerance;
    stale.entries.front().tolerance *= 2;
    mfv::verify::write_reference_file(ref, stale);
    const auto restamped = mfv::verify::bless_references(suite, {}, false);
    BOOST_TEST(restamped.find("0 changed") != std::string::npos, restamped);
    BOOST_TEST(restamped.find("(1 more with another tolerance or cond)") != std::string::npos, restamped);
    BOOST_TEST(mfv::verify::read_reference_file(ref).entries.front().tolerance == fresh_tolerance);
    BOOST_TEST(mfv::verify::bless_references(suite, {}, false).find("nothing changed: file left as it is") != std::string::npos);
  }
  // The checksum: SHA-256 (FIPS 180-4 vectors) of all lines but the last two; one byte changed
  // by hand is refused naming the file, and bless rewrites the file with a valid checksum.
  BOOST_TEST(mfv::sha256_hex("abc") == "ba7816bf8f01cfea414140de5dae2223b00361a396177a9cb410ff61f20015ad");
  BOOST_TEST(mfv::sha256_hex("") == "e3b0c44298fc1c149afbf4c8996fb92427ae41e4649b934ca495991b7852b855");
  BOOST_TEST(mfv::sha256_hex("abcdbcdecdefdefgefghfghighijhijkijkljklmklmnlmnomnopnopq") ==
             "248d6a61d20638b8e5c026930c3e6039a33ce45964ff2167f6ecedd419db06c1");
  {
    const std::string text = mfv::read_file(ref);
    const auto last_two = text.rfind('\n', text.rfind('\n', text.size() - 2) - 1);
    BOOST_TEST(text.find(mfv::sha256_hex(text.substr(0, last_two + 1))) == text.size() - 68);
    std::string edited = text;
    const auto digit = edited.find("\"value\": \"") + 10;
    edited[digit] = edited[digit] == '1' ? '2' : '1';
    mfv::write_file_atomically(ref, edited);
    const auto hand_edited = mfv::verify::run_suite(suite, {});
    BOOST_TEST(mfv::verify::exit_code(hand_edited) == 2);
    BOOST_TEST(hand_edited.checks.back().message.find("ref.json: checksum mismatch") != std::string::npos);
    const auto reblessed = mfv::verify::bless_references(suite, {}, false);
    BOOST_TEST(reblessed.find("previous file unreadable") != std::string::npos);
    BOOST_TEST(mfv::read_file(ref) != edited);
    BOOST_TEST(mfv::verify::exit_code(mfv::verify::run_suite(suite, {})) == 0);
  }
  // A corrupt file is an error with its name.
  mfv::write_file_atomically(ref, "{ not json");
  const auto corrupt = mfv::verify::run_suite(suite, {});
  BOOST_TEST(mfv::verify::exit_code(corrupt) == 2);
  BOOST_TEST(corrupt.checks.back().message.find("ref.json: not valid JSON") != std::string::npos);
}

// JSON and JUnit carry every check; --rerun-failed selects exactly the failed ones; filters
// select subtrees.
BOOST_AUTO_TEST_CASE(outputs_filters_and_rerun) {
  Scratch s;
  const auto path = s.suite(kCase2d + scheme("rsph1", "claims = { d_x = 2 }\n") + scheme("cspm") + "\n[[check]]\ntype = \"reproduction\"\n");
  const auto suite = mfv::verify::load_suite(path);
  const auto all = mfv::verify::run_suite(suite, {});
  const auto json = nlohmann::json::parse(mfv::verify::results_json(all));
  BOOST_TEST(json["checks"].size() == all.checks.size());
  BOOST_TEST(json["exit_code"].get<int>() == 1);
  const auto junit = mfv::verify::results_junit(all);
  BOOST_TEST(junit.find("tests=\"" + std::to_string(all.checks.size()) + "\" failures=\"" +
                        std::to_string(all.count(CheckStatus::fail)) + "\"") != std::string::npos);
  BOOST_TEST(junit.find("<failure message=") != std::string::npos);
  const auto results_path = (s.dir / "results.json").string();
  mfv::write_file_atomically(results_path, mfv::verify::results_json(all));
  mfv::verify::RunOptions rerun;
  rerun.only = mfv::verify::failed_ids_from_json(results_path);
  BOOST_TEST(rerun.only.size() == all.count(CheckStatus::fail));
  const auto again = mfv::verify::run_suite(suite, rerun);
  BOOST_TEST(again.checks.size() == rerun.only.size());
  BOOST_TEST(again.count(CheckStatus::fail) == again.checks.size());
  mfv::verify::RunOptions filter;
  filter.filters = {"reproduction/p2/cubic/cspm"};
  const auto some = mfv::verify::run_suite(suite, filter);
  BOOST_TEST(!some.checks.empty());
  for (const auto& c : some.checks) BOOST_TEST(c.scheme == "cspm");
  filter.filters = {"reproduction/*/*/rsph1/corner/d_*"};
  for (const auto& c : mfv::verify::run_suite(suite, filter).checks) {
    BOOST_TEST(c.particle_class == "corner");
    BOOST_TEST(c.derivative.rfind("d_", 0) == 0u);
  }
}

// Same suite, same verdicts and numbers, whatever the thread count.
BOOST_AUTO_TEST_CASE(deterministic_across_threads) {
  Scratch s;
  const auto suite = mfv::verify::load_suite(s.suite(kCase2d + scheme("rdsph2") + scheme("dsph") +
                                                      "\n[[check]]\ntype = \"reproduction\"\n[[check]]\ntype = \"moments\"\nsample = 2\n"));
  const int threads = omp_get_max_threads();
  omp_set_num_threads(1);
  auto one = nlohmann::json::parse(mfv::verify::results_json(mfv::verify::run_suite(suite, {})));
  omp_set_num_threads(std::max(2, threads));
  auto two = nlohmann::json::parse(mfv::verify::results_json(mfv::verify::run_suite(suite, {})));
  omp_set_num_threads(threads);
  one.erase("seconds");
  two.erase("seconds");
  BOOST_TEST(one.dump() == two.dump());
}

// What a task of a run contributes crosses between ranks as bytes (spread.hpp): every member of
// every struct in it comes back with every bit, and bytes cut short are refused.
BOOST_AUTO_TEST_CASE(a_contribution_crosses_ranks_whole) {
  using namespace mfv::verify;
  detail::Contribution c;
  CheckResult r;
  r.id = "convergence/a/cubic/rsph2/interior/d_x";
  r.type = "convergence", r.case_name = "a", r.kernel = "cubic", r.scheme = "rsph2", r.particle_class = "interior", r.derivative = "d_x";
  r.dimension = 2, r.claimed = 3, r.achieved = 4, r.achieved_is_lower_bound = true, r.better = true;
  r.status = CheckStatus::skipped, r.worst_ratio = 0.1 + 0.2, r.n_particles = 1u << 20, r.n_not_evaluated = 7;
  r.message = std::string("with a \0 inside", 15), r.skip = Skip::inconclusive, r.scheme_named_by_suite = true, r.user = true;
  r.convergence.emplace();
  r.convergence->observed = 1.5, r.convergence->observed_linf = std::nan(""), r.convergence->expected = 2, r.convergence->band = 0.3;
  r.convergence->two_sided = false, r.convergence->pairwise = {1.1, 1.2};
  r.convergence->levels = {{0.5, 0.25, 1e-3, 2e-3, 81}, {0.25, 0.125, 1e-4, 2e-4, 289}};
  c.checks = {r, CheckResult{}};
  ParticleMap m;
  m.id = "reproduction/a/cubic/x", m.dimension = 3, m.positions = {{1.0L / 3, 2, 3}}, m.particle_class = {4}, m.outputs = {"value"};
  m.achieved = {{-2}}, m.ratio = {{1.5}};
  c.maps = {m};
  ReferenceEntry e;
  e.id = "reference/a/cubic/rsph2/particle-3/d_x", e.case_name = "a", e.kernel = "cubic", e.scheme = "rsph2", e.output = "d_x";
  e.particle = 3, e.h = 0.1L, e.value = 1.0L / 7, e.tolerance = 1e-17L, e.cond = 12.5L, e.status = "singular", e.cond_tolerance = 1e-15L;
  c.computed_refs["reference/r.toml"] = {e};
  c.canary_runs["broken"] = 2;
  c.canary_failures["broken"] = {"one", "two"};
  c.dimension_of_case["a"] = 2;

  const std::string bytes = detail::to_bytes(c);
  const auto back = detail::contribution_from_bytes(bytes);
  BOOST_TEST(detail::to_bytes(back) == bytes);
  BOOST_REQUIRE(back.checks.size() == 2);
  const auto& b = back.checks[0];
  BOOST_TEST((b.id == r.id && b.type == r.type && b.case_name == r.case_name && b.kernel == r.kernel && b.scheme == r.scheme &&
              b.particle_class == r.particle_class && b.derivative == r.derivative));
  BOOST_TEST((b.dimension == 2 && b.claimed == 3 && b.achieved == 4 && b.achieved_is_lower_bound && b.better));
  BOOST_TEST((b.status == CheckStatus::skipped && b.worst_ratio == r.worst_ratio && b.n_particles == r.n_particles && b.n_not_evaluated == 7));
  BOOST_TEST((b.message == r.message && b.skip == Skip::inconclusive && b.scheme_named_by_suite && b.user));
  BOOST_REQUIRE(b.convergence.has_value());
  const auto& k = *b.convergence;
  BOOST_TEST((k.observed == 1.5 && std::isnan(k.observed_linf) && k.expected == 2 && k.band == 0.3 && !k.two_sided && k.pairwise == r.convergence->pairwise));
  BOOST_REQUIRE(k.levels.size() == 2);
  BOOST_TEST((k.levels[1].dx == 0.25 && k.levels[1].h == 0.125 && k.levels[1].l2 == 1e-4 && k.levels[1].linf == 2e-4 && k.levels[1].particles == 289u));
  BOOST_TEST(!back.checks[1].convergence.has_value());
  BOOST_REQUIRE(back.maps.size() == 1);
  const auto& n = back.maps[0];
  BOOST_TEST((n.id == m.id && n.dimension == 3 && n.positions == m.positions && n.particle_class == m.particle_class && n.outputs == m.outputs &&
              n.achieved == m.achieved && n.ratio == m.ratio));
  BOOST_REQUIRE(back.computed_refs.count("reference/r.toml") == 1);
  const auto& f = back.computed_refs.at("reference/r.toml").at(0);
  BOOST_TEST((f.id == e.id && f.case_name == e.case_name && f.kernel == e.kernel && f.scheme == e.scheme && f.output == e.output));
  BOOST_TEST((f.particle == 3 && f.h == e.h && f.value == e.value && f.tolerance == e.tolerance && f.cond == e.cond && f.status == e.status &&
              f.cond_tolerance == e.cond_tolerance));
  BOOST_TEST((back.canary_runs == c.canary_runs && back.canary_failures == c.canary_failures && back.dimension_of_case == c.dimension_of_case));

  std::size_t refused = 0;
  for (std::size_t cut = 0; cut < bytes.size(); ++cut) {
    try {
      (void)detail::contribution_from_bytes(std::string_view(bytes).substr(0, cut));
    } catch (const std::length_error&) {
      ++refused;
    }
  }
  BOOST_TEST(refused == bytes.size());
  BOOST_CHECK_THROW((void)detail::contribution_from_bytes(bytes + "x"), std::length_error);
}
