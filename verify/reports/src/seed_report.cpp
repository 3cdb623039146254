#include "mfv/verify/reports/seed_report.hpp"

#include "mfv/core/error.hpp"
#include "mfv/core/file.hpp"
#include "mfv/core/format.hpp"
#include "mfv/fields/polynomial.hpp"
#include "mfv/particles/generators.hpp"
#include "mfv/schemes/scheme.hpp"
#include "mfv/verify/reports/plots.hpp"
#include "mfv/verify/seed/seed_tables.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <filesystem>

namespace mfv::verify {

namespace {

namespace fs = std::filesystem;

/// Value and first derivative of a 1D scheme at one particle.
std::pair<Real, Real> eval1(const std::string& scheme, ParticleSet<1, Real> set, const std::string& eq, Index particle) {
  sample_field(set, "f", seed_function<1, Real>(eq), true);
  EvaluationRequest req;
  req.targets = {particle};
  const auto ev = evaluate(*make_scheme<1, Real>(scheme), set, Kernel::from_name("cubic"), Real(1.5), req, default_cond_max<Real>());
  return {ev.value(0, 0), ev.value(0, 1)};
}

struct Page {
  std::string md, html;
  std::string dir;
  ReportFigures figures;
  void heading(int level, const std::string& text) {
    md += std::string(static_cast<std::size_t>(level), '#') + " " + text + "\n\n";
    html += fmt::format("<h{0}>{1}</h{0}>\n", level, text);
  }
  void paragraph(const std::string& text) {
    md += text + "\n\n";
    html += "<p>" + text + "</p>\n";
  }
  void figure(const std::string& file, const std::string& caption) {
    md += "![" + caption + "](" + file + ")\n\n*" + caption + "*\n\n";
    html += "<figure>" + inline_svg(dir + "/" + file) + "<figcaption>" + caption + "</figcaption></figure>\n";
    figures.files.push_back(dir + "/" + file);
  }
  /// A Markdown table cell: a literal '|' (as in |error|) escaped.
  static std::string cell(const std::string& s) {
    std::string out;
    for (const char c : s) out += c == '|' ? std::string("\\|") : std::string(1, c);
    return out;
  }
  void table(const std::vector<std::string>& head, const std::vector<std::vector<std::string>>& rows) {
    md += "|";
    for (const auto& h : head) md += " " + cell(h) + " |";
    md += "\n|";
    for (std::size_t k = 0; k < head.size(); ++k) md += "---|";
    md += "\n";
    html += "<table><tr>";
    for (const auto& h : head) html += "<th>" + h + "</th>";
    html += "</tr>\n";
    for (const auto& r : rows) {
      md += "|";
      html += "<tr>";
      for (const auto& c : r) {
        md += " " + cell(c) + " |";
        html += "<td>" + c + "</td>";
      }
      md += "\n";
      html += "</tr>\n";
    }
    md += "\n";
    html += "</table>\n";
  }
  void number(const std::string& name, double v) { figures.numbers.emplace_back(name, v); }
};

/// v with `digits` significant digits (4 by default), as the report prints its numbers.
std::string significant(double v, int digits = 4) { return format_significant(v, digits); }

/// Tables 1-4: every printed cell recomputed, and the literal reading of Table 4.
void tables_section(Page& page, const std::string& published_path) {
  const auto cells = reproduce_seed_tables(load_published(published_path));
  std::size_t matched = 0;
  for (const auto& c : cells) matched += c.match;
  page.heading(2, "Tables 1-4");
  page.paragraph(fmt::format("{} of {} printed cells reproduced at the printed precision (|computed - printed| &le; half a unit "
                             "of the last printed digit). Reading: particles at x = 1..20, V = 1, cubic spline, h = 1.5 "
                             "(Table 2: 1.2), particle 11, side = (x &gt; 10), left-hand forms x, x, x^3, DSPH with the exact "
                             "value and gradient as prior; Table 3: particles 7..14; Table 4: particles 8 and 10 move and keep "
                             "their labels, checked over a 45-point (m, n) sweep.",
                             matched, cells.size()));
  page.number("tables_matched", static_cast<double>(matched));
  std::vector<std::vector<std::string>> rows;
  for (const auto& c : cells) {
    const auto& p = c.published;
    const std::string computed = c.sweep_points > 1 ? significant(static_cast<double>(c.sweep_min), 10) + " .. " + significant(static_cast<double>(c.sweep_max), 10)
                                                    : format_roundtrip(c.computed);
    rows.push_back({std::to_string(p.table), p.row, p.quantity, p.column, p.text, computed,
                    std::string(c.match ? "&#10003;" : "&#10007; MISMATCH") + (c.tie ? " (rounding tie)" : "")});
    page.number(fmt::format("table{}/{}/{}/{}", p.table, p.row, p.quantity, p.column), static_cast<double>(c.computed));
  }
  page.table({"table", "row", "quantity", "column", "printed", "computed", "match"}, rows);
  const auto lit = table4_literal_reading();
  page.paragraph(fmt::format("Table 4 read literally (particles 8 and 12 move) would not give one value: the first-order RDSPH "
                             "value of particle 11 ranges over {} .. {} and its derivative over {} .. {} on the same sweep. The "
                             "exact rounding tie: the first-order RDSPH cubic value of Table 1 is exactly 2535.25, printed 2535.3.",
                             significant(static_cast<double>(lit.value_min), 8), significant(static_cast<double>(lit.value_max), 8),
                             significant(static_cast<double>(lit.derivative_min), 8), significant(static_cast<double>(lit.derivative_max), 8)));
}

/// Fig. 3: DSPH f(10) and f'(10) over the (m, n) moves of particles 11 and 12.
void fig3_section(Page& page, const std::string& out_dir) {
  std::vector<double> ms, ns, ev, ed;
  for (int i = 0; i < 20; ++i) ms.push_back(-0.5 + 0.05 * i);
  for (int j = 0; j < 30; ++j) ns.push_back(-0.5 + 0.05 * j);
  double worst_v = 0, worst_d = 0;
  for (const double n : ns)
    for (const double m : ms) {
      const auto v = eval1("dsph", seed::fig2<Real>(Real(m), Real(n)), "eq13", 9);
      const auto d = eval1("dsph", seed::fig2<Real>(Real(m), Real(n)), "eq15", 9);
      ev.push_back(static_cast<double>(std::fabs(v.first - 100)));
      ed.push_back(static_cast<double>(std::fabs(d.second - 10)));
      worst_v = std::max(worst_v, ev.back());
      worst_d = std::max(worst_d, ed.back());
    }
  page.heading(2, "Fig. 3: DSPH at particle 10 for moved particles 11 and 12");
  page.paragraph(fmt::format("The paper: all errors of f(10) (eq. 13) and f'(10) (eq. 15) are 0 for m in [-0.5, 0.5) and n in "
                             "[-0.5, 1). Recomputed on a 20 x 30 grid of (m, n): max |f(10) - 100| = {}, max |f'(10) - 10| = {} "
                             "(round-off: the other side never enters, eqs. 14 and 16).",
                             significant(worst_v, 3), significant(worst_d, 3)));
  page.number("fig3/max_value_error", worst_v);
  page.number("fig3/max_derivative_error", worst_d);
  plot_heat_map(out_dir + "/fig3-value.svg", "Fig. 3: |DSPH f(10) - 100|, eq. 13", "m (move of particle 11)",
                "n (move of particle 12)", ms, ns, ev, "|error|");
  page.figure("fig3-value.svg", "Fig. 3 recomputed: DSPH value error at particle 10 over (m, n)");
  plot_heat_map(out_dir + "/fig3-derivative.svg", "Fig. 3: |DSPH f'(10) - 10|, eq. 15", "m (move of particle 11)",
                "n (move of particle 12)", ms, ns, ed, "|error|");
  page.figure("fig3-derivative.svg", "Fig. 3 recomputed: DSPH derivative error at particle 10 over (m, n)");
}

/// Fig. 7: DSPH at particle 11 (eq. 30) with particles 8 and 10 moved.
void fig7_section(Page& page, const std::string& out_dir) {
  std::vector<double> ms, ns, ev, ed;
  for (int i = 0; i < 19; ++i) ms.push_back(-0.45 + 0.05 * i);
  for (int j = 0; j < 19; ++j) ns.push_back(0.025 + 0.025 * j);
  double vmin = 1e300, vmax = -1e300, dmin = 1e300, dmax = -1e300;
  for (const double n : ns)
    for (const double m : ms) {
      const auto r = eval1("dsph", seed::fig6<Real>(Real(m), Real(n)), "eq30", 10);
      ev.push_back(static_cast<double>(r.first - 231));
      ed.push_back(static_cast<double>(r.second - 32));
      vmin = std::min(vmin, ev.back()), vmax = std::max(vmax, ev.back());
      dmin = std::min(dmin, ed.back()), dmax = std::max(dmax, ed.back());
    }
  page.heading(2, "Fig. 7: DSPH at particle 11 for moved particles 8 and 10");
  page.paragraph(fmt::format("The paper plots the DSPH results (no numbers are printed) and states that RDSPH does not depend on "
                             "the moves (Table 4). Recomputed on a 19 x 19 grid of (m, n), reading: particles 8 and 10 move "
                             "(docs/seed.md): DSPH value error f(11) - 231 in [{}, {}], derivative error f'(11) - 32 in "
                             "[{}, {}]. DSPH depends on the other side's positions (eq. 12: B over all neighbours), RDSPH does "
                             "not (Table 4 above).",
                             significant(vmin), significant(vmax), significant(dmin), significant(dmax)));
  page.number("fig7/value_error_min", vmin);
  page.number("fig7/value_error_max", vmax);
  page.number("fig7/derivative_error_min", dmin);
  page.number("fig7/derivative_error_max", dmax);
  plot_heat_map(out_dir + "/fig7-value.svg", "Fig. 7: DSPH f(11) - 231, eq. 30", "m (move of particle 8)", "n (move of particle 10)", ms,
                ns, ev, "error");
  page.figure("fig7-value.svg", "Fig. 7 recomputed: DSPH value error at particle 11 over (m, n)");
  plot_heat_map(out_dir + "/fig7-derivative.svg", "Fig. 7: DSPH f'(11) - 32, eq. 30", "m (move of particle 8)",
                "n (move of particle 10)", ms, ns, ed, "error");
  page.figure("fig7-derivative.svg", "Fig. 7 recomputed: DSPH derivative error at particle 11 over (m, n)");
}

/// DSPH on the Fig. 8 layout for other readings of the paper's "h = 1.5", to see whether one
/// matches its DSPH 5.25: per h, the largest |error of f| and the particles not evaluated.
std::vector<std::vector<std::string>> dsph_for_other_h(Page& page, const ParticleSet<2, Real>& set,
                                                       const PiecewisePolynomial<2, Real>& field, const Kernel& kernel) {
  std::vector<std::vector<std::string>> alt;
  for (const Real hh : {Real(1.5) * Real(0.25), Real(1.5) * Real(0.375), Real(1.5) * Real(0.5), Real(1.5)}) {
    const auto ev = evaluate(*make_scheme<2, Real>("dsph"), set, kernel, hh, {}, default_cond_max<Real>());
    double mf = 0;
    std::size_t bad = 0;
    for (std::size_t t = 0; t < ev.targets.size(); ++t) {
      if (ev.diagnostics[t].status != SolveStatus::ok) {
        ++bad;
        continue;
      }
      mf = std::max(mf, static_cast<double>(std::fabs(ev.value(t, 0) - field.derivative({0, 0}, set.positions[ev.targets[t]],
                                                                                        set.sides[ev.targets[t]]))));
    }
    alt.push_back({significant(static_cast<double>(hh), 4), significant(mf, 3), std::to_string(bad)});
    page.number("fig9/dsph/max_error_f_h=" + significant(static_cast<double>(hh), 4), mf);
  }
  return alt;
}

/// Figs. 9 and 10: the 2D model.
void fig9_10_section(Page& page, const std::string& out_dir) {
  auto set = seed::fig8<Real>();
  const auto field = seed_function<2, Real>("eq33");
  sample_field(set, "f", field, true);
  const Real h = Real(1.5) * Real(0.375);
  const auto kernel = Kernel::from_name("cubic");
  const auto nb = find_neighbors<2, Real>(set.positions, 2 * h);
  std::vector<double> px, py, side;
  for (std::size_t j = 0; j < set.size(); ++j) {
    px.push_back(static_cast<double>(set.positions[j][0]));
    py.push_back(static_cast<double>(set.positions[j][1]));
    side.push_back(set.sides[j]);
  }
  std::vector<std::pair<std::string, std::vector<double>>> vtk{{"side", side}};
  struct Claim {
    std::string scheme, label, paper_f, paper_d;
  };
  const std::vector<Claim> claims{{"dsph", "DSPH", "max error 5.25", "max derivative error reaches 4"},
                                  {"rdsph1", "first-order RDSPH", "less than 0.2", "small errors near interface and boundary"},
                                  {"rdsph2", "second-order RDSPH", "accurate", "accurate"}};
  std::vector<std::vector<std::string>> summary;
  std::vector<double> conds, counts;
  for (const auto& c : claims) {
    const auto ev = evaluate(*make_scheme<2, Real>(c.scheme), set, nb, kernel, h, {}, default_cond_max<Real>());
    std::vector<double> ef, ex, ey;
    double mf = 0, mx = 0, my = 0;
    for (std::size_t t = 0; t < ev.targets.size(); ++t) {
      const auto i = ev.targets[t];
      const auto err = [&](std::size_t o, const MultiIndex<2>& a) {
        return static_cast<double>(std::fabs(ev.value(t, o) - field.derivative(a, set.positions[i], set.sides[i])));
      };
      ef.push_back(err(0, {0, 0}));
      ex.push_back(err(1, {1, 0}));
      ey.push_back(err(2, {0, 1}));
      mf = std::max(mf, ef.back()), mx = std::max(mx, ex.back()), my = std::max(my, ey.back());
      if (c.scheme == "rdsph2") {
        conds.push_back(static_cast<double>(ev.diagnostics[t].cond));
        counts.push_back(ev.diagnostics[t].n_neighbors);
      }
    }
    summary.push_back({c.label, c.paper_f, significant(mf, 3), c.paper_d, significant(mx, 3), significant(my, 3)});
    page.number("fig9/" + c.scheme + "/max_error_f", mf);
    page.number("fig10/" + c.scheme + "/max_error_fx", mx);
    page.number("fig10/" + c.scheme + "/max_error_fy", my);
    plot_particle_map(out_dir + "/fig9-" + c.scheme + ".svg", "Fig. 9: |error of f|, " + c.label, px, py, ef, "|error|");
    plot_particle_map(out_dir + "/fig10-" + c.scheme + "-x.svg", "Fig. 10: |error of df/dx|, " + c.label, px, py, ex, "|error|");
    plot_particle_map(out_dir + "/fig10-" + c.scheme + "-y.svg", "Fig. 10: |error of df/dy|, " + c.label, px, py, ey, "|error|");
    vtk.emplace_back("error_f_" + c.scheme, ef);
    vtk.emplace_back("error_fx_" + c.scheme, ex);
    vtk.emplace_back("error_fy_" + c.scheme, ey);
  }
  page.heading(2, "Figs. 9 and 10: the 2D model (Fig. 8, eq. 33)");
  page.paragraph("Reading (docs/seed.md): y spacing 0.25 in [-5, 5]; x = 0, &plusmn;0.25, &plusmn;0.75, &plusmn;1, ... "
                 "(spacings alternating 0.25, 0.5 outwards, up to |x| &le; 5: 27 columns); V = 0.375 x 0.25; side 1 for "
                 "x &ge; 0 (eq. 33); the paper's \"h = 1.5\" read as 1.5 times the mean x spacing, h = 0.5625; DSPH with the "
                 "exact prior.");
  page.table({"scheme", "paper: error of f", "max |error of f|", "paper: derivatives", "max |error of f_x|", "max |error of f_y|"},
             summary);
  const auto alt = dsph_for_other_h(page, set, field, kernel);
  page.paragraph("Discrepancies, stated rather than tuned away: the paper's DSPH maximum error of f is 5.25, ours 3.02 with "
                 "this reading (an independent computation, docs/seed.md, also gives 3.0); the paper's DSPH derivative "
                 "error \"reaches 4\", ours stays below 0.8. First-order RDSPH (0.19, \"less than 0.2\") and second-order RDSPH "
                 "(exact to round-off) agree with the paper. Other readings of h tried for DSPH (max |error of f|; particles "
                 "not evaluated):");
  page.table({"h", "DSPH max |error of f|", "not evaluated"}, alt);
  for (const auto& c : claims) page.figure("fig9-" + c.scheme + ".svg", "Fig. 9 recomputed: |error of f| per particle, " + c.label);
  for (const auto& c : claims) {
    page.figure("fig10-" + c.scheme + "-x.svg", "Fig. 10 recomputed: |error of df/dx| per particle, " + c.label);
    page.figure("fig10-" + c.scheme + "-y.svg", "Fig. 10 recomputed: |error of df/dy| per particle, " + c.label);
  }
  plot_histogram(out_dir + "/fig8-cond.svg", "Second-order RDSPH on Fig. 8: condition numbers (scaled basis)", "cond", conds, 30, true);
  plot_histogram(out_dir + "/fig8-neighbours.svg", "Fig. 8 layout, h = 0.5625: neighbours per particle", "n_neighbors", counts, 20,
                 false);
  page.heading(2, "Conditioning and neighbours (Fig. 8 layout)");
  page.figure("fig8-cond.svg", "Condition numbers of the second-order RDSPH systems");
  page.figure("fig8-neighbours.svg", "Neighbour counts");
  write_vtk_points(out_dir + "/fig8.vtk", "Yan & Xu 2015 Fig. 8 layout: per-particle errors", [&] {
    std::vector<std::vector<double>> pts;
    for (std::size_t j = 0; j < px.size(); ++j) pts.push_back({px[j], py[j]});
    return pts;
  }(), vtk);
  page.figures.files.push_back(out_dir + "/fig8.vtk");
  page.paragraph("Per-particle errors of the three schemes for ParaView: <a href=\"fig8.vtk\">fig8.vtk</a> (VTK PolyData).");
}

}  // namespace

ReportFigures write_seed_report(const std::string& out_dir, const std::string& published_path) {
  if (!gnuplot_available()) throw InputError("gnuplot is not installed (apt-get install gnuplot-nox): cannot draw the seed report");
  fs::create_directories(out_dir);
  Page page;
  page.dir = out_dir;
  page.heading(1, "Yan & Xu (2015) reproduced");
  page.paragraph("Every table and figure of the seed paper recomputed by MFVerify's reference library (long double), next to "
                 "what the paper printed or claimed. Regenerate with <code>./build/verify/mfverify report --seed --out "
                 "reports/seed</code> (also run by <code>./scripts/main-job.sh</code>). Readings where the paper is ambiguous "
                 "follow docs/seed.md and are stated with each item.");

  tables_section(page, published_path);
  fig3_section(page, out_dir);
  fig7_section(page, out_dir);
  fig9_10_section(page, out_dir);

  const std::string html = "<!DOCTYPE html>\n<html><head><meta charset=\"utf-8\"><title>Yan &amp; Xu (2015) reproduced</title>\n"
                           "<style>body{font-family:sans-serif;max-width:1000px;margin:2em auto;padding:0 1em}"
                           "table{border-collapse:collapse;margin:1em 0}td,th{border:1px solid #aaa;padding:2px 6px;font-size:90%}"
                           "figure{margin:1em 0}figcaption{font-style:italic}svg{max-width:100%;height:auto}</style>\n"
                           "</head><body>\n" + page.html + "</body></html>\n";
  write_file_atomically(out_dir + "/index.html", html);
  write_file_atomically(out_dir + "/index.md", page.md);
  page.figures.files.push_back(out_dir + "/index.html");
  page.figures.files.push_back(out_dir + "/index.md");
  return page.figures;
}

}  // namespace mfv::verify
