#include "operator_pages.hpp"

#include "mfv/core/file.hpp"
#include "mfv/core/format.hpp"
#include "mfv/verify/reports/markdown_html.hpp"
#include "mfv/verify/runner/runner.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <map>
#include <set>

namespace mfv::verify::detail {

namespace {

/// An operator family: its page, its operator's columns in every dimension, what it shows.
struct Family {
  const char* page;
  const char* title;
  Operator op;
  std::vector<std::string> columns;
  const char* about;
};

const std::vector<Family>& families() {
  static const std::vector<Family> all{
      {"laplacian", "The Laplacian", Operator::laplacian, {"lap"},
       "The viscous and diffusion terms: a scheme's own Laplacian (the pair forms, sph's sum_j V_j (f_j - f_i) lap W_ij) or the "
       "trace of its second derivatives. The matrix gives the degree of the vector monomials m_b e_c it reproduces per particle "
       "class; the studies its observed order, claim + 1 - 2 (docs/mathematics.md, \"Operators\")."},
      {"divergence", "The divergence", Operator::divergence, {"div"},
       "The continuity equation's velocity divergence, sum_c D_c u_c from the scheme's first derivatives of each component; "
       "expected order claim + 1 - 1."},
      {"curl", "The curl", Operator::curl, {"curl", "curl_x", "curl_y", "curl_z"},
       "D_x v - D_y u in 2D, the three components in 3D, from the scheme's first derivatives; expected order claim + 1 - 1."},
  };
  return all;
}

bool is_conservation(const CheckSpec& c) {
  return std::holds_alternative<ConservationCheck>(c) || std::holds_alternative<AdjointCheck>(c);
}

bool has_operators(const CheckSpec& c) {
  const auto* r = std::get_if<ReproductionCheck>(&c);
  return r && std::any_of(r->operators.begin(), r->operators.end(), [](Operator op) { return op != Operator::derivatives; });
}

/// The achieved degree per (scheme, dimension, column) and class, the lowest over cases and
/// kernels, as the console's matrix writes it ('+' above the claim, '!' below it, '-' none).
std::string degree_matrix(const RunResult& run, const Family& f, const std::vector<std::string>& schemes) {
  struct Cell {
    int achieved = 1 << 20, claimed = 1 << 20;
    bool present = false;
  };
  using Row = std::tuple<std::size_t, int, std::string>;  // scheme's place in the suite, dimension, column
  std::map<Row, std::map<ParticleClass, Cell>> rows;
  std::set<std::string> without;  // schemes skipped as not offering the operator
  for (const auto& c : run.checks) {
    if (c.type != "reproduction" || std::find(f.columns.begin(), f.columns.end(), c.derivative) == f.columns.end()) continue;
    const auto place = static_cast<std::size_t>(std::find(schemes.begin(), schemes.end(), c.scheme) - schemes.begin());
    const auto cls = particle_class_from_string(c.particle_class);
    if (c.status == CheckStatus::skipped || !cls) continue;
    auto& cell = rows[Row{place, c.dimension, c.derivative}][*cls];
    cell.present = true;
    cell.achieved = std::min(cell.achieved, c.achieved);
    cell.claimed = std::min(cell.claimed, c.claimed);
  }
  for (const auto& c : run.checks)
    if (c.type == "reproduction" && c.status == CheckStatus::skipped && c.id.ends_with(std::string("/") + to_string(f.op)))
      without.insert(c.scheme);
  if (rows.empty()) return {};
  std::string md = "| scheme | dim | column |";
  std::string sep = "|---|---|---|";
  const auto classes = table_classes(std::any_of(run.checks.begin(), run.checks.end(),
                                                 [](const CheckResult& c) { return c.particle_class == "near-wall"; }));
  for (const auto cls : classes) md += std::string(" ") + to_string(cls) + " |", sep += "---|";
  md += "\n" + sep + "\n";
  for (const auto& [row, cells] : rows) {
    const auto& [place, dim, column] = row;
    md += fmt::format("| {} | {}D | {} |", place < schemes.size() ? schemes[place] : std::string("?"), dim, column);
    for (const auto cls : classes) {
      const auto it = cells.find(cls);
      if (it == cells.end() || !it->second.present) {
        md += " . |";
        continue;
      }
      const auto& cell = it->second;
      const std::string degree = cell.achieved < 0 ? "-" : std::to_string(cell.achieved);
      md += " " + degree + (cell.achieved > cell.claimed ? "+" : cell.achieved < cell.claimed ? " **!**" : "") + " |";
    }
    md += "\n";
  }
  md += "\n";
  if (!without.empty()) {
    std::string names;
    for (const auto& n : without) names += (names.empty() ? "" : ", ") + n;
    md += fmt::format("Not offered ({} needs {}): {}.\n\n", to_string(f.op), operator_needs(f.op), names);
  }
  return md;
}

/// Per scheme and check type: the cases judged, whether the property holds on all, the claim
/// and the worst residual / tolerance.
std::string conservation_table(const RunResult& run, const std::vector<std::string>& schemes) {
  struct Row {
    std::size_t judged = 0, held = 0;
    bool claimed = false, failed = false;
    double worst = 0;
    std::string worst_case;
  };
  std::map<std::pair<std::string, std::size_t>, Row> rows;  // (type, scheme's place)
  for (const auto& c : run.checks) {
    if ((c.type != "conservation" && c.type != "adjoint") || c.status == CheckStatus::skipped) continue;
    const auto place = static_cast<std::size_t>(std::find(schemes.begin(), schemes.end(), c.scheme) - schemes.begin());
    auto& r = rows[{c.type, place}];
    ++r.judged;
    r.held += c.achieved == 1;
    r.claimed = r.claimed || c.claimed == 1;
    r.failed = r.failed || c.status != CheckStatus::pass;
    if (c.worst_ratio >= r.worst) r.worst = c.worst_ratio, r.worst_case = c.case_name + " / " + c.kernel;
  }
  if (rows.empty()) return {};
  std::string md = "| check | scheme | claimed | holds on | worst residual / tolerance (case / kernel) | verdict |\n"
                   "|---|---|---|---|---|---|\n";
  for (const auto& [key, r] : rows)
    md += fmt::format("| {} | {} | {} | {} of {} cases | {} ({}) | {} |\n", key.first,
                      key.second < schemes.size() ? schemes[key.second] : std::string("?"), r.claimed ? "yes" : "no", r.held, r.judged,
                      format_significant(r.worst, 3), r.worst_case, r.failed ? "**FAIL**" : "pass");
  return md + "\n";
}

}  // namespace

bool has_operator_pages(const Suite& suite, const std::vector<StudySection>& studies) {
  return std::any_of(suite.checks.begin(), suite.checks.end(), [](const CheckSpec& c) { return has_operators(c) || is_conservation(c); }) ||
         std::any_of(studies.begin(), studies.end(), [](const StudySection& s) { return s.op != Operator::derivatives; });
}

std::vector<Page> write_operator_pages(const Suite& suite, const std::vector<StudySection>& studies, const std::string& out_dir,
                                       std::vector<std::string>& files) {
  Suite checks_only = suite;
  checks_only.checks.clear();
  for (const auto& c : suite.checks)
    if (has_operators(c) || is_conservation(c)) checks_only.checks.push_back(c);
  const RunResult run = checks_only.checks.empty() ? RunResult{} : run_suite(checks_only, RunOptions{});
  std::vector<std::string> schemes;
  for (const auto& s : suite.schemes) schemes.push_back(s.name);
  std::vector<Page> pages;
  const auto write_page = [&](const std::string& page, const std::string& title, const std::string& md, const std::string& html) {
    write_file_atomically(out_dir + "/" + page + ".md", "# " + title + "\n\n" + md);
    write_file_atomically(out_dir + "/" + page + ".html", html_document(title, html));
    files.push_back(out_dir + "/" + page + ".md");
    files.push_back(out_dir + "/" + page + ".html");
    pages.push_back({title, page});
  };
  for (const auto& f : families()) {
    const std::string matrix = degree_matrix(run, f, schemes);
    std::string md, html;
    std::size_t n_studies = 0;
    for (const auto& s : studies) n_studies += s.op == f.op;
    if (matrix.empty() && n_studies == 0) continue;
    md += std::string(f.about) + "\n\n";
    if (!matrix.empty()) {
      const std::string part = "## Achieved degree on vector monomials\n\nThe lowest over the suite's cases and kernels; '+' above "
                               "the claim, '!' below it (a failure), '-' not even constants, '.' class absent.\n\n" + matrix;
      md += part;
      html += markdown_to_html(part);
    }
    if (n_studies > 0) {
      const std::string head = "## Refinement studies\n\n";
      md += head;
      html += markdown_to_html(head);
      for (const auto& s : studies)
        if (s.op == f.op) md += s.markdown, html += s.html;
    }
    write_page(f.page, std::string(f.title) + ": suite '" + suite.name + "'", md, markdown_to_html(f.about) + html);
  }
  const std::string table = conservation_table(run, schemes);
  if (!table.empty()) {
    const std::string about =
        "The symmetric pair form conserves momentum: sum_i V_i G_i = 0 for every field (the conservation check: the column "
        "sums of the gradient's weights). With sph's divergence it satisfies summation by parts, sum_i V_i u_i . G(f)_i + "
        "sum_i V_i f_i D(u)_i = 0 (the adjoint check: V_i phi_ik + V_k psi_ki = 0 for every pair). Judged against round-off "
        "of the sums (docs/tolerances.md, \"conservation\"); a consistent gradient misses by the size of its terms, reported "
        "as a property of the scheme, a failure only where claimed.";
    const std::string md = about + "\n\n" + table;
    write_page("conservation", "Conservation: suite '" + suite.name + "'", md, markdown_to_html(md));
  }
  return pages;
}

}  // namespace mfv::verify::detail
