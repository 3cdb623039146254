#include "mfv/verify/reports/convergence_report.hpp"

#include "mfv/core/error.hpp"
#include "mfv/core/file.hpp"
#include "mfv/core/format.hpp"
#include "mfv/verify/studies/decomposition.hpp"
#include "mfv/verify/reports/markdown_html.hpp"
#include "operator_pages.hpp"
#include "mfv/verify/reports/plots.hpp"
#include "mfv/verify/schemes/registry.hpp"

#include "mfv/verify/cases/setup.hpp"

#include <fmt/format.h>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <memory>

#include <unistd.h>

namespace mfv::verify {

namespace {

/// The smoothing / discretisation split of a study at the h of its level 0: unperturbed lattices
/// of spacing dx0, dx0/2, ... over the same domain, the continuous form by quadrature at the
/// particle nearest the centre and at the free boundary x = 0. Returns the Markdown; adds plots.
std::string decomposition_section(const StudyResult& r, const std::string& out_dir, const std::string& stem, std::string& html,
                                  std::vector<std::string>& files) {
  const auto& spec = r.spec;
  if (spec.field.everywhere.empty())
    throw InputError("convergence check on '" + spec.base.name + "': decompose needs one field everywhere (no interface)");
  const double h0 = r.levels.front().h, dx0 = r.levels.front().dx;
  const double length = dx0 * (spec.base.count.front() - 1), ratio = h0 / dx0;
  const quadrature::Tolerance tol{1e-11, 1e-14};
  ConvergenceStudy d;
  switch (r.dimension) {
    case 1: d = discretisation_convergence<1>(spec.scheme, spec.kernel, h0, length, ratio, spec.levels, spec.field, tol); break;
    case 2: d = discretisation_convergence<2>(spec.scheme, spec.kernel, h0, length, ratio, spec.levels, spec.field, tol); break;
    default: d = discretisation_convergence<3>(spec.scheme, spec.kernel, h0, length, ratio, spec.levels, spec.field, tol); break;
  }
  std::string md = fmt::format("#### Smoothing and discretisation errors of {} at fixed h = {:.4g}\n\nOn unperturbed lattices "
                               "of [0, {:.4g}]^{} refined from dx = {:.4g}: the smoothing error |continuous - exact| (the "
                               "continuous form by GSL quadrature over the lattice's cells, [-dx/2, L + dx/2]^d) depends on dx only "
                               "through that domain: constant at the interior particle, changing at the boundary particle as the "
                               "box edge closes in on x = 0; the discretisation error |discrete - continuous| vanishes as dx -> 0.\n\n```\n{}```\n\n",
                               spec.scheme, h0, length, r.dimension, dx0, d.report);
  html += markdown_to_html(md);
  for (const bool interior : {true, false}) {
    std::vector<Series> series;
    for (std::size_t o = 0; o < d.outputs.size(); ++o) {
      Series disc, smooth;
      disc.title = "discretisation " + d.outputs[o];
      smooth.title = "smoothing " + d.outputs[o];
      smooth.style = "linespoints dashtype 2 pt 6 ps 0.6";
      for (const auto& lv : d.levels) {
        disc.x.push_back(lv.dx);
        smooth.x.push_back(lv.dx);
        disc.y.push_back((interior ? lv.discretisation_interior : lv.discretisation_boundary).at(o));
        smooth.y.push_back((interior ? lv.smoothing_interior : lv.smoothing_boundary).at(o));
      }
      series.push_back(disc);
      series.push_back(smooth);
    }
    const std::string where = interior ? "interior" : "boundary";
    const std::string file = stem + "-decomposition-" + where + ".svg";
    const std::string title = fmt::format("{} {} {}D at fixed h = {:.4g}, {} particle", spec.scheme, spec.kernel, r.dimension, h0, where);
    plot_loglog(out_dir + "/" + file, title, "dx", "|error|", series);
    md += "![" + title + "](" + file + ")\n\n";
    html += "<figure>" + inline_svg(out_dir + "/" + file) + "<figcaption>" + title +
            ": smoothing (dashed) and discretisation (solid) errors</figcaption></figure>\n";
    files.push_back(out_dir + "/" + file);
  }
  return md;
}

}  // namespace

ConvergenceSummary write_convergence_report(const Suite& suite, const std::string& out_dir, bool show_progress,
                                            const std::string& command) {
  if (!gnuplot_available()) throw InputError("gnuplot is not installed (apt-get install gnuplot-nox): cannot draw the report");
  std::filesystem::create_directories(out_dir);
  ConvergenceSummary sum;
  std::string md = "# Convergence studies of suite '" + suite.name + "'\n\n";
  std::string html;
  if (!command.empty()) md += "Written by `" + command + "` (regenerate it with that command).\n\n";
  md += "Errors of every derivative against the exact field, per particle class, on lattices refined by halving dx (seeded "
        "perturbations scaled with dx). Norms: Linf = max |e|, L1 = sum V|e| / sum V, L2 = sqrt(sum V e^2 / sum V). Orders: "
        "least squares of log L2 against log h over the asymptotic range (levels above 100 x their round-off floor, extended "
        "from the finest level while the pairwise orders agree within 0.5; an order outside its band is judged over the levels "
        "where the pairwise orders settled, within band / 2 of each other, and is inconclusive where fewer than three did); expected order = claim + 1 - |a|; the band is "
        "two-sided in the classes the check names (by default the interior ones: too fast fails too) and one-sided elsewhere "
        "(at least the expected order; see docs/tolerances.md). In the plots: the L2 error per level (points), the expected slope through the finest level "
        "(dashed grey) and the least-squares fit over the levels it used (dotted black).\n\n";
  html += markdown_to_html(md.substr(md.find("\n\n") + 2));
  const auto studies = convergence_studies(suite);
  if (studies.empty()) throw InputError(suite.path + ": the suite has no convergence check");
  int index = 0;
  std::vector<detail::StudySection> sections;
  for (const auto& spec : studies) {
    ++index;
    if (show_progress)
      std::fprintf(stderr, "study %d/%zu: %s %s on %s (%dD, %d levels)\n", index, studies.size(), study_label(spec).c_str(),
                   spec.kernel.c_str(), spec.base.name.c_str(), spec.base.dimension, spec.levels);
    const auto r = run_study(spec, show_progress ? progress_bar() : Progress{});
    const auto checks = convergence_checks(r);
    std::size_t failed = 0, inconclusive = 0;
    for (const auto& c : checks) {
      inconclusive += c.skip == Skip::inconclusive;
      failed += c.status != CheckStatus::pass && c.skip != Skip::inconclusive;
    }
    sum.all_within_band = sum.all_within_band && failed == 0;
    std::string stem = fmt::format("{}-{}-{}", spec.base.name, spec.kernel, spec.scheme);
    if (spec.op != Operator::derivatives) stem += std::string("-") + to_string(spec.op);
    const std::string table = study_markdown(r, false);
    detail::StudySection section{spec.op, table, markdown_to_html(table)};
    for (const auto& [cls, fits] : r.orders) {
      std::vector<Series> series;
      for (std::size_t o = 0; o < fits.size(); ++o) {
        Series s;
        s.title = fmt::format("{} (fit {}, expected {:g})", r.outputs[o],
                              std::isnan(fits[o].least_squares) ? std::string("-") : format_significant(fits[o].least_squares, 3),
                              fits[o].expected);
        std::vector<double> floor;
        for (const auto& lv : r.levels) {
          s.x.push_back(spec.fixed_h ? lv.dx : lv.h);
          s.y.push_back(lv.norms.at(cls)[o].l2);
          floor.push_back(lv.norms.at(cls)[o].floor);
        }
        series.push_back(s);
        // The expected slope through the finest level, dashed.
        Series e;
        e.title = "";
        e.style = "lines dashtype 2 lc rgb 'gray'";
        const double x1 = s.x.back(), y1 = s.y.back();
        for (const double x : s.x) {
          e.x.push_back(x);
          e.y.push_back(y1 * std::pow(x / x1, fits[o].expected));
        }
        if (y1 > 0) series.push_back(e);
        // The fitted line over the levels it used, dotted.
        if (fits[o].n_used >= 2 && std::isfinite(fits[o].least_squares)) {
          double mx = 0, my = 0, m = 0;
          for (std::size_t l = static_cast<std::size_t>(fits[o].first_level); l < s.x.size(); ++l)
            if (s.y[l] > 100 * floor[l]) mx += std::log(s.x[l]), my += std::log(s.y[l]), m += 1;
          mx /= m, my /= m;
          Series fl;
          fl.style = "lines dashtype 3 lw 2 lc rgb 'black'";
          for (std::size_t l = static_cast<std::size_t>(fits[o].first_level); l < s.x.size(); ++l) {
            if (!(s.y[l] > 100 * floor[l])) continue;
            fl.x.push_back(s.x[l]);
            fl.y.push_back(std::exp(my + fits[o].least_squares * (std::log(s.x[l]) - mx)));
          }
          series.push_back(fl);
        }
      }
      const std::string file = stem + "-" + to_string(cls) + ".svg";
      const std::string title = fmt::format("{} {} {}D, {}: L2 error", study_label(spec), spec.kernel, r.dimension, to_string(cls));
      plot_loglog(out_dir + "/" + file, title, spec.fixed_h ? "dx" : "h", "L2 error", series);
      section.markdown += "![" + title + "](" + file + ")\n\n";
      section.html += "<figure>" + inline_svg(out_dir + "/" + file) + "<figcaption>" + title +
                      " (dashed grey: expected slope; dotted black: least-squares fit)</figcaption></figure>\n";
      sum.files.push_back(out_dir + "/" + file);
    }
    if (spec.decompose) section.markdown += decomposition_section(r, out_dir, stem, section.html, sum.files);
    md += section.markdown;
    html += section.html;
    sections.push_back(std::move(section));
    double seconds = 0;
    for (const auto& lv : r.levels) seconds += lv.seconds;
    sum.text += fmt::format("{} {} {}D on {}: {} levels up to {} particles, {} of {} orders within the band{} ({:.2f} s)\n", study_label(spec),
                            spec.kernel, r.dimension, spec.base.name, r.levels.size(), r.levels.back().n_particles,
                            checks.size() - failed - inconclusive, checks.size(),
                            inconclusive ? fmt::format(", {} inconclusive", inconclusive) : std::string(), seconds);
  }
  if (detail::has_operator_pages(suite, sections)) {
    const std::string head = "## Pages per operator family\n\nEach with the achieved degree of its columns on vector monomials and "
                             "its refinement studies; conservation with the pair forms' sums:\n\n";
    md += head;
    html += markdown_to_html(head) + "<ul>\n";
    for (const auto& p : detail::write_operator_pages(suite, sections, out_dir, sum.files)) {
      md += fmt::format("- [{}]({}.md)\n", p.title, p.name);
      html += fmt::format("<li><a href=\"{}.html\">{}</a></li>\n", p.name, xml_escape(p.title));
    }
    md += "\n";
    html += "</ul>\n";
  }
  write_file_atomically(out_dir + "/index.md", md);
  write_file_atomically(out_dir + "/index.html", html_document("Convergence studies of suite '" + suite.name + "'", html));
  sum.files.push_back(out_dir + "/index.md");
  sum.files.push_back(out_dir + "/index.html");
  return sum;
}

}  // namespace mfv::verify
