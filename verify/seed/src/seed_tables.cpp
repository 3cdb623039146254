#include "mfv/verify/seed/seed_tables.hpp"

#include "mfv/core/error.hpp"
#include "mfv/core/format.hpp"
#include "mfv/fields/polynomial.hpp"
#include "mfv/particles/generators.hpp"
#include "mfv/schemes/scheme.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>

namespace mfv::verify {

namespace {


/// The (m, n) sweep of Table 4: m in (-0.5, 0.5) for particle 8, n in (0, 0.5) for particle
/// 10 (or 12 in the literal reading): 9 x 5 interior points.
std::vector<std::pair<Real, Real>> table4_sweep() {
  std::vector<std::pair<Real, Real>> pts;
  for (int a = -4; a <= 4; ++a)
    for (int b = 1; b <= 5; ++b) pts.emplace_back(Real(a) / Real(10), Real(b) / Real(12));
  return pts;
}

std::string function_of_row(const PublishedValue& p) {
  if (p.row == "linear") return "eq29";
  if (p.row == "quadratic") return "eq30";
  if (p.row == "cubic") return "eq31";
  throw InputError::at(p.source, p.line, "row", "unknown row '" + p.row + "' for table " + std::to_string(p.table));
}

/// Value (quantity "function") or first derivative of one scheme column at one particle.
Real compute(ParticleSet<1, Real> set, const std::string& equation, Real h, Index particle, const PublishedValue& p) {
  const auto field = seed_function<1, Real>(equation);
  sample_field(set, "f", field, true);
  const bool derivative = p.quantity == "derivative";
  if (p.column == "exact")
    return field.derivative(MultiIndex<1>{derivative ? 1 : 0}, set.positions[particle], set.sides[particle]);
  if (p.column != "dsph" && p.column != "rdsph1" && p.column != "rdsph2")
    throw InputError::at(p.source, p.line, "column", "unknown column '" + p.column + "'");
  const auto scheme = make_scheme<1, Real>(p.column);
  const auto kernel = Kernel::from_name("cubic");
  EvaluationRequest req;
  req.targets = {particle};
  const auto ev = evaluate(*scheme, set, kernel, h, req, default_cond_max<Real>());
  if (ev.diagnostics[0].status != SolveStatus::ok)
    throw InputError::at(p.source, p.line, "", "the recomputation is " + std::string(to_string(ev.diagnostics[0].status)));
  return ev.value(0, derivative ? 1 : 0);
}

}  // namespace

std::vector<SeedCell> reproduce_seed_tables(const std::vector<PublishedValue>& published) {
  std::vector<SeedCell> out;
  for (const auto& p : published) {
    SeedCell c;
    c.published = p;
    if (p.table == 1 || p.table == 2) {
      const Real h = p.table == 1 ? Real(1.5) : Real(1.2);
      c.computed = compute(seed::fig4<Real>(), function_of_row(p), h, 10, p);
      c.sweep_min = c.sweep_max = c.computed;
      c.setup = fmt::format("Fig. 4, particle 11, h = {}, {}", p.table == 1 ? "1.5" : "1.2", function_of_row(p));
    } else if (p.table == 3) {
      const auto particle = parse_integer(p.row);
      if (!particle || *particle < 7 || *particle > 14)
        throw InputError::at(p.source, p.line, "row", "table 3 rows are particles 7..14, got '" + p.row + "'");
      c.computed = compute(seed::fig5<Real>(), "eq32", Real(1.5), static_cast<Index>(*particle - 7), p);
      c.sweep_min = c.sweep_max = c.computed;
      c.setup = "Fig. 5, particle " + p.row + ", h = 1.5, eq32";
    } else if (p.table == 4) {
      const std::string eq = function_of_row(p);
      bool first = true;
      Real worst = 0;
      c.sweep_points = 0;
      for (const auto& [m, n] : table4_sweep()) {
        const Real v = compute(seed::fig6<Real>(m, n), eq, Real(1.5), 10, p);
        if (first) c.sweep_min = c.sweep_max = v;
        c.sweep_min = std::min(c.sweep_min, v);
        c.sweep_max = std::max(c.sweep_max, v);
        if (first || std::fabs(v - p.value) > worst) {
          worst = std::fabs(v - p.value);
          c.computed = v;
        }
        first = false;
        ++c.sweep_points;
      }
      c.setup = fmt::format("Fig. 6, particles 8 and 10 moved over a {}-point (m, n) sweep, particle 11, h = 1.5, {}",
                            c.sweep_points, eq);
    } else {
      throw InputError::at(p.source, p.line, "table", "no recomputation for table " + std::to_string(p.table));
    }
    c.match = matches_printed(c.computed, p) && matches_printed(c.sweep_min, p) && matches_printed(c.sweep_max, p);
    c.tie = is_rounding_tie(c.computed, p);
    out.push_back(c);
  }
  return out;
}

LiteralReading table4_literal_reading() {
  LiteralReading r{0, 0, 0, 0, 0};
  const auto kernel = Kernel::from_name("cubic");
  const auto scheme = make_scheme<1, Real>("rdsph1");
  bool first = true;
  for (const auto& [m, n] : table4_sweep()) {
    auto set = seed::fig4<Real>();
    set.positions[7][0] += m;
    set.positions[11][0] += n;
    sample_field(set, "f", seed_function<1, Real>("eq30"), true);
    EvaluationRequest req;
    req.targets = {10};
    const auto ev = evaluate(*scheme, set, kernel, Real(1.5), req, default_cond_max<Real>());
    const Real v = ev.value(0, 0), d = ev.value(0, 1);
    if (first) r = {v, v, d, d, 0};
    r.value_min = std::min(r.value_min, v);
    r.value_max = std::max(r.value_max, v);
    r.derivative_min = std::min(r.derivative_min, d);
    r.derivative_max = std::max(r.derivative_max, d);
    ++r.sweep_points;
    first = false;
  }
  return r;
}

std::string seed_tables_markdown(const std::vector<SeedCell>& cells) {
  std::string md;
  std::size_t n_match = 0, n_tie = 0;
  for (const auto& c : cells) {
    n_match += c.match;
    n_tie += c.tie;
  }
  md += "# Yan & Xu (2015), Tables 1-4, recomputed\n\n";
  md += fmt::format("{} of {} printed cells reproduced at the printed precision.\n\n", n_match, cells.size());
  md += "Reading of the paper: docs/seed.md (particles at x = 1..20, V = 1, cubic spline, "
        "side = (x > 10), left-hand forms x, x, x^3, DSPH prior = exact value and gradient; "
        "Table 4: particles 8 and 10 move and keep their side labels). A cell matches when "
        "|computed - printed| <= 0.5 * 10^-decimals (+ 64 eps |printed| so that exact rounding "
        "ties can land on either side).\n\n";
  md += "| table | row | quantity | column | printed | computed | abs. difference | verdict |\n";
  md += "|---|---|---|---|---|---|---|---|\n";
  for (const auto& c : cells) {
    const auto& p = c.published;
    std::string computed = format_roundtrip(c.computed);
    if (c.sweep_points > 1)
      computed = fmt::format("{} .. {} ({} points)", format_significant(c.sweep_min, 12),
                             format_significant(c.sweep_max, 12), c.sweep_points);
    std::string verdict = c.match ? "match" : "**MISMATCH**";
    if (c.tie) verdict += " (rounding tie)";
    md += fmt::format("| {} | {} | {} | {} | {} | {} | {} | {} |\n", p.table, p.row, p.quantity, p.column, p.text,
                      computed, format_significant(std::fabs(c.computed - p.value), 3), verdict);
  }
  if (n_tie > 0)
    md += "\nRounding ties: the exact value lies half-way between two printed values (for example "
          "the first-order RDSPH cubic value of Table 1 is exactly 2535.25, printed 2535.3: the "
          "paper rounds half up).\n";
  const auto lit = table4_literal_reading();
  md += fmt::format(
      "\nTable 4, the literal reading (the text says particles 8 and 12 move): over the same "
      "{}-point sweep the first-order RDSPH value of particle 11 ranges over {} .. {} and its "
      "derivative over {} .. {}. The paper prints one value (230.875, 33.5, equal to Table 1), "
      "which only holds when the moved particles are on the other side of particle 11, as read "
      "here.\n",
      lit.sweep_points, format_significant(lit.value_min, 8), format_significant(lit.value_max, 8),
      format_significant(lit.derivative_min, 8), format_significant(lit.derivative_max, 8));
  return md;
}

}  // namespace mfv::verify
