// Reports: the seed report regenerated in a temporary directory has every plot (non-empty SVG
// drawn by gnuplot), a self-contained HTML page and numbers that come from the run: they are
// recomputed here and found on the page, and a changed published value turns its mark into a
// mismatch. The convergence report draws a plot per study and class.
#define BOOST_TEST_MODULE reports
#include "test_support.hpp"

#include "mfv/core/file.hpp"
#include "mfv/core/format.hpp"
#include "mfv/fields/polynomial.hpp"
#include "mfv/particles/generators.hpp"
#include "mfv/schemes/scheme.hpp"
#include "mfv/core/error.hpp"
#include "mfv/verify/reports/compare.hpp"
#include "mfv/verify/reports/convergence_report.hpp"
#include "mfv/verify/reports/results.hpp"
#include "mfv/verify/reports/seed_report.hpp"
#include "mfv/verify/seed/seed_tables.hpp"

#include <cmath>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>

#include <unistd.h>

namespace fs = std::filesystem;

namespace {

std::string slurp(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

std::size_t count(const std::string& text, const std::string& what) {
  std::size_t n = 0;
  for (auto pos = text.find(what); pos != std::string::npos; pos = text.find(what, pos + what.size())) ++n;
  return n;
}

using mfv::test::TempDir;

const std::string kPublished = mfv::test::source_path("reference/published/yan-xu-2015-tables.csv");

}  // namespace

BOOST_AUTO_TEST_CASE(seed_report_has_every_figure_and_the_runs_numbers) {
  TempDir dir("seed-report");
  const auto figures = mfv::verify::write_seed_report(dir.path.string(), kPublished);

  // Every file written exists and is non-empty; every SVG is an SVG drawn by gnuplot.
  std::size_t svgs = 0;
  for (const auto& f : figures.files) {
    BOOST_TEST_CONTEXT(f) {
      BOOST_TEST(fs::exists(f));
      BOOST_TEST(fs::file_size(f) > 0u);
      if (fs::path(f).extension() == ".svg") {
        ++svgs;
        const std::string svg = slurp(f);
        BOOST_TEST(svg.find("<svg") != std::string::npos);
        BOOST_TEST(svg.find("GNUPLOT") != std::string::npos);
      }
    }
  }
  // The figures of the seed's report: Figs. 3 and 7 (value and derivative), Figs. 9 and 10 per scheme,
  // the conditioning and neighbour histograms, and the VTK file.
  for (const std::string name : {"fig3-value.svg", "fig3-derivative.svg", "fig7-value.svg", "fig7-derivative.svg", "fig9-dsph.svg",
                                 "fig9-rdsph1.svg", "fig9-rdsph2.svg", "fig10-dsph-x.svg", "fig10-dsph-y.svg", "fig10-rdsph1-x.svg",
                                 "fig10-rdsph2-y.svg", "fig8-cond.svg", "fig8-neighbours.svg", "fig8.vtk", "index.md", "index.html"})
    BOOST_TEST_CONTEXT(name) { BOOST_TEST((fs::exists(dir.path / name) && fs::file_size(dir.path / name) > 0)); }
  BOOST_TEST(svgs >= 15u);

  // The HTML page is self-contained: every SVG inlined, no image fetched from elsewhere.
  const std::string html = slurp(dir.path / "index.html");
  BOOST_TEST(count(html, "<svg") == svgs);
  BOOST_TEST(html.find("<img") == std::string::npos);

  // Tables 1-4: the computed column is the run's value, recomputed here.
  const std::string md = slurp(dir.path / "index.md");
  std::map<std::string, double> numbers(figures.numbers.begin(), figures.numbers.end());
  const auto cells = mfv::verify::reproduce_seed_tables(mfv::verify::load_published(kPublished));
  BOOST_TEST(numbers.at("tables_matched") == static_cast<double>(cells.size()));
  for (const auto& c : cells) {
    const auto& p = c.published;
    BOOST_TEST_CONTEXT("table " << p.table << " " << p.row << " " << p.quantity << " " << p.column) {
      if (c.sweep_points <= 1) {
        const std::string row = "| " + p.text + " | " + mfv::format_roundtrip(c.computed) + " | &#10003;";
        BOOST_TEST(md.find(row) != std::string::npos);
      }
      BOOST_TEST(numbers.at("table" + std::to_string(p.table) + "/" + p.row + "/" + p.quantity + "/" + p.column) ==
                 static_cast<double>(c.computed));
    }
  }

  // Fig. 9: the maximum errors of f, recomputed here on the Fig. 8 layout, are the report's.
  auto set = mfv::seed::fig8<mfv::Real>();
  const auto field = mfv::seed_function<2, mfv::Real>("eq33");
  mfv::sample_field(set, "f", field, true);
  const mfv::Real h = mfv::Real(0.5625);
  for (const std::string scheme : {"dsph", "rdsph1", "rdsph2"}) {
    const auto ev = mfv::evaluate(*mfv::make_scheme<2, mfv::Real>(scheme), set, mfv::Kernel::from_name("cubic"), h, {},
                                  mfv::default_cond_max<mfv::Real>());
    double worst = 0;
    for (std::size_t t = 0; t < ev.targets.size(); ++t) {
      const auto i = ev.targets[t];
      worst = std::max(worst, static_cast<double>(std::fabs(ev.value(t, 0) - field.derivative(mfv::MultiIndex<2>{}, set.positions[i], set.sides[i]))));
    }
    BOOST_TEST_CONTEXT(scheme) {
      BOOST_TEST(numbers.at("fig9/" + scheme + "/max_error_f") == worst);
      BOOST_TEST(md.find("| " + mfv::format_significant(worst, 3) + " |") != std::string::npos);
    }
  }
}

// The match marks are computed: a published value changed by one printed unit is reported as a
// mismatch, and only that one.
BOOST_AUTO_TEST_CASE(seed_report_marks_a_changed_published_value) {
  TempDir dir("seed-report-mismatch");
  std::string csv = slurp(kPublished);
  const std::string cell = "1,quadratic,function,dsph,4,241.3443,";
  const auto pos = csv.find(cell);
  BOOST_REQUIRE(pos != std::string::npos);
  csv.replace(pos, cell.size(), "1,quadratic,function,dsph,4,241.3444,");
  const auto changed = (dir.path / "changed.csv").string();
  mfv::write_file_atomically(changed, csv);
  const auto figures = mfv::verify::write_seed_report((dir.path / "out").string(), changed);
  const std::string md = slurp(dir.path / "out" / "index.md");
  BOOST_TEST(count(md, "MISMATCH") == 1u);
  BOOST_TEST(md.find("| 241.3444 | 241.34426229508196722 | &#10007; MISMATCH") != std::string::npos);
  std::map<std::string, double> numbers(figures.numbers.begin(), figures.numbers.end());
  BOOST_TEST(numbers.at("tables_matched") == 77.0);
}

// A convergence report: one log-log plot per study and class, the tables, and the verdicts of
// the same studies as the run's convergence checks.
BOOST_AUTO_TEST_CASE(convergence_report_plots_every_class) {
  TempDir dir("convergence-report");
  const std::string toml = R"toml(
name = "tiny-convergence"
tolerances = "TOLERANCES"
[[case]]
name = "1d"
generator = "lattice"
dimension = 1
count = 33
dx = 0.03125
perturbation = 0.2
seed = 5
kernels = ["cubic"]
support_over_dx = 3.2
[[scheme]]
name = "rsph1"
[[check]]
type = "convergence"
cases = ["1d"]
schemes = ["rsph1"]
levels = 5
field = "sin(3*x + 0.2) + exp(x)"
)toml";
  std::string text = toml;
  text.replace(text.find("TOLERANCES"), 10, mfv::test::source_path("reference/tolerances.toml"));
  const auto path = (dir.path / "suite.toml").string();
  mfv::write_file_atomically(path, text);
  const auto suite = mfv::verify::load_suite(path);
  const auto summary = mfv::verify::write_convergence_report(suite, (dir.path / "out").string(), false);
  BOOST_TEST(summary.all_within_band);
  std::size_t svgs = 0;
  for (const auto& f : summary.files) {
    BOOST_TEST((fs::exists(f) && fs::file_size(f) > 0));
    svgs += fs::path(f).extension() == ".svg";
  }
  BOOST_TEST(svgs == 2u);  // interior-perturbed and boundary
  BOOST_TEST(fs::exists(dir.path / "out" / "1d-cubic-rsph1-interior-perturbed.svg"));
  const std::string md = slurp(dir.path / "out" / "index.md");
  BOOST_TEST(md.find("### rsph1 with cubic on case '1d'") != std::string::npos);
  BOOST_TEST(count(slurp(dir.path / "out" / "index.html"), "<svg") == svgs);
}

// The pages per operator family: the Laplacian's matrix (what each scheme reproduces, who does
// not offer it) and its study with its plot, the divergence's study, the conservation table
// (sph-sym holds everywhere, sph nowhere), all linked from the index; a suite of derivatives
// only has none.
BOOST_AUTO_TEST_CASE(operator_family_pages) {
  TempDir dir("operator-report");
  const std::string toml = R"toml(
name = "tiny-operators"
tolerances = "TOLERANCES"
[[case]]
name = "p"
generator = "lattice"
dimension = 2
count = 8
dx = 0.125
perturbation = 0.15
seed = 5
periodic = ["x", "y"]
kernels = ["quintic"]
support_over_dx = 3.2
[[scheme]]
name = "sph"
[[scheme]]
name = "sph-sym"
[[scheme]]
name = "brookshaw"
[[check]]
type = "reproduction"
operators = ["laplacian", "divergence"]
[[check]]
type = "conservation"
[[check]]
type = "convergence"
schemes = ["brookshaw"]
operators = ["laplacian"]
levels = 3
field = "sin(6.283185307179586*x)*cos(6.283185307179586*y)"
[[check]]
type = "convergence"
schemes = ["sph-sym"]
operators = ["divergence"]
levels = 3
components = ["sin(6.283185307179586*x)", "cos(6.283185307179586*y)"]
)toml";
  std::string text = toml;
  text.replace(text.find("TOLERANCES"), 10, mfv::test::source_path("reference/tolerances.toml"));
  const auto path = (dir.path / "suite.toml").string();
  mfv::write_file_atomically(path, text);
  const auto summary = mfv::verify::write_convergence_report(mfv::verify::load_suite(path), (dir.path / "out").string(), false);
  BOOST_TEST(summary.all_within_band);
  const auto out = dir.path / "out";
  for (const std::string page : {"laplacian", "divergence", "conservation"}) {
    BOOST_TEST(fs::exists(out / (page + ".md")));
    BOOST_TEST(fs::exists(out / (page + ".html")));
  }
  BOOST_TEST(!fs::exists(out / "curl.md"));  // neither checked nor studied
  const std::string lap = slurp(out / "laplacian.md");
  BOOST_TEST(lap.find("| brookshaw | 2D | lap | . | 0 | . | . | . |") != std::string::npos, lap);
  BOOST_TEST(lap.find("| sph | 2D | lap | . | 0 | . | . | . |") != std::string::npos);
  BOOST_TEST(lap.find("Not offered (laplacian needs a Laplacian output or the pure second derivatives): sph-sym.") != std::string::npos);
  BOOST_TEST(lap.find("### brookshaw laplacian with quintic on case 'p' (2D, dx/h fixed, periodic in x, y)") != std::string::npos);
  BOOST_TEST(lap.find("(p-quintic-brookshaw-laplacian-interior-perturbed.svg)") != std::string::npos);
  BOOST_TEST(count(slurp(out / "laplacian.html"), "<svg") == 1u);
  BOOST_TEST(slurp(out / "divergence.md").find("### sph-sym divergence with quintic") != std::string::npos);
  const std::string cons = slurp(out / "conservation.md");
  BOOST_TEST(cons.find("| conservation | sph-sym | yes | 1 of 1 cases |") != std::string::npos, cons);
  BOOST_TEST(cons.find("| conservation | sph | no | 0 of 1 cases |") != std::string::npos);
  const std::string index = slurp(out / "index.md");
  BOOST_TEST(index.find("- [Conservation: suite 'tiny-operators'](conservation.md)") != std::string::npos);
  BOOST_TEST(slurp(out / "index.html").find("<a href=\"laplacian.html\">") != std::string::npos);
}

namespace {

mfv::verify::CheckResult made_check(const std::string& id, const std::string& type, mfv::verify::CheckStatus status, double ratio,
                                    int achieved = -1) {
  mfv::verify::CheckResult c;
  c.id = id;
  c.type = type;
  c.status = status;
  c.worst_ratio = ratio;
  c.claimed = achieved;
  c.achieved = achieved;
  return c;
}

/// A results file written by results_json and read back by compare's reader.
mfv::verify::ResultsFile written(const TempDir& dir, const std::string& name, const mfv::verify::RunResult& r) {
  const auto path = (dir.path / name).string();
  mfv::write_file_atomically(path, mfv::verify::results_json(r));
  return mfv::verify::read_results_file(path);
}

}  // namespace

// compare: every kind of change between two runs written by results_json (format 3, with the
// convergence numbers), the verdict, and what the reader refuses.
BOOST_AUTO_TEST_CASE(compare_lists_every_kind_of_change) {
  using mfv::verify::CheckStatus;
  using Kind = mfv::verify::Change::Kind;
  TempDir dir("compare");
  mfv::verify::RunResult base, head;
  base.suite_name = head.suite_name = "default";
  base.checks = {made_check("reproduction/a/cubic/cspm/interior/d_x", "reproduction", CheckStatus::pass, 0.01, 1),
                 made_check("reproduction/a/cubic/cspm/boundary/d_x", "reproduction", CheckStatus::pass, 0.02, 1),
                 made_check("reference/a/cubic/cspm", "reference", CheckStatus::pass, 0.001),
                 made_check("reference/a/cubic/sph", "reference", CheckStatus::pass, 1e-6),
                 made_check("moments/a/cubic/rsph2/interior", "moments", CheckStatus::fail, 3, 1),
                 made_check("kernels/cubic", "kernels", CheckStatus::pass, 0.1)};
  head.checks = base.checks;
  head.checks[0] = made_check("reproduction/a/cubic/cspm/interior/d_x", "reproduction", CheckStatus::fail, 4, 0);  // failing, lower
  head.checks[2].worst_ratio = 0.05;   // 50x: drift
  head.checks[3].worst_ratio = 5e-3;   // 5000x from 1e-6, but 5x from the floor 1e-3: not drift
  head.checks[4] = made_check("moments/a/cubic/rsph2/interior", "moments", CheckStatus::pass, 0.5, 2);  // passing, higher
  head.checks.pop_back();                                                                                 // removed
  head.checks.push_back(made_check("kernels/quintic", "kernels", CheckStatus::pass, 0.1));               // added
  auto conv = made_check("convergence/s/cubic/rsph2/interior-uniform/d_x", "convergence", CheckStatus::pass, 0.1);
  conv.convergence = mfv::verify::ConvergenceNumbers{2.0, 2.1, 2, 0.3, true, {1.9, 2.0}, {{0.1, 0.2, 1e-3, 2e-3, 100}}};
  base.checks.push_back(conv);
  conv.convergence->observed = 1.85;  // moved by 0.15
  head.checks.push_back(conv);
  const auto b = written(dir, "base.json", base), h = written(dir, "head.json", head);
  BOOST_TEST(b.format == 3);
  BOOST_REQUIRE(b.checks.back().observed_order.has_value());
  BOOST_TEST(*b.checks.back().observed_order == 2.0);
  const auto c = mfv::verify::compare_results(b, h, {});
  std::map<Kind, std::vector<std::string>> got;
  for (const auto& x : c.changes) got[x.kind].push_back(x.id);
  BOOST_TEST(got[Kind::newly_failing] == std::vector<std::string>{"reproduction/a/cubic/cspm/interior/d_x"});
  BOOST_TEST(got[Kind::degree_lowered] == std::vector<std::string>{"reproduction/a/cubic/cspm/interior/d_x"});
  BOOST_TEST(got[Kind::drift] == std::vector<std::string>{"reference/a/cubic/cspm"});
  BOOST_TEST(got[Kind::order_moved] == std::vector<std::string>{"convergence/s/cubic/rsph2/interior-uniform/d_x"});
  BOOST_TEST(got[Kind::newly_passing] == std::vector<std::string>{"moments/a/cubic/rsph2/interior"});
  BOOST_TEST(got[Kind::degree_raised] == std::vector<std::string>{"moments/a/cubic/rsph2/interior"});
  BOOST_TEST(got[Kind::added] == std::vector<std::string>{"kernels/quintic"});
  BOOST_TEST(got[Kind::removed] == std::vector<std::string>{"kernels/cubic"});
  BOOST_TEST(c.changes.size() == 8u);
  BOOST_TEST(c.worse());
  BOOST_TEST(c.drifted());
  BOOST_TEST(c.matched == 6u);
  // The same run against itself: nothing.
  const auto same = mfv::verify::compare_results(b, b, {});
  BOOST_TEST(same.changes.empty());
  BOOST_TEST(!same.worse());
  BOOST_TEST(count(mfv::verify::comparison_text(same, b, b, {}), "COMPARE: SAME (no changes)") == 1u);
  const auto md = mfv::verify::comparison_markdown(c, b, h, {});
  BOOST_TEST(count(md, "### newly failing (1)") == 1u);
  BOOST_TEST(count(md, "| `reference/a/cubic/cspm` | 0.001 | 0.05 (50x) |") == 1u);
  // Refused: another suite; a newer format; a duplicated id; not a results file.
  head.suite_name = "geometry";
  BOOST_CHECK_THROW(mfv::verify::compare_results(b, written(dir, "other.json", head), {}), mfv::InputError);
  const auto refused = [&](const std::string& text, const std::string& expected) {
    const auto path = (dir.path / "bad.json").string();
    mfv::write_file_atomically(path, text);
    try {
      (void)mfv::verify::read_results_file(path);
      BOOST_ERROR("accepted: " << text);
    } catch (const mfv::InputError& e) {
      BOOST_TEST_CONTEXT(text) BOOST_TEST(count(e.what(), expected) == 1u);
    }
  };
  refused(R"({"format": "mfverify-results-4", "suite": "default", "checks": []})", "this one reads formats 1 to 3");
  refused(R"({"format": "mfverify-results-3", "checks": [{"id": "a", "status": "pass"}, {"id": "a", "status": "pass"}]})", "appears twice");
  refused(R"({"name": "x"})", "not a results file");
  refused("", "not JSON");
}
