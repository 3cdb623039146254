#include "mfv/verify/reports/eval_output.hpp"

#include "mfv/core/format.hpp"

#include <fmt/format.h>

#include <limits>
#include <vector>

namespace mfv::verify {

template <int Dim, typename Scalar>
std::string format_evaluation_csv(const Evaluation<Dim, Scalar>& ev, int digits) {
  std::string out = "index";
  for (const auto& o : ev.outputs) out += "," + o.name;
  const bool chain = !ev.fallback_schemes.empty();
  out += chain ? ",n_neighbors,n_same_side,cond,status,fallback\n" : ",n_neighbors,n_same_side,cond,status\n";
  for (std::size_t t = 0; t < ev.targets.size(); ++t) {
    const auto& d = ev.diagnostics[t];
    const std::size_t given = d.fallback > 0 ? ev.fallback_outputs[static_cast<std::size_t>(d.fallback - 1)] : ev.outputs.size();
    out += std::to_string(ev.targets[t]);
    for (std::size_t c = 0; c < ev.outputs.size(); ++c) {
      out += ",";
      if (d.status != SolveStatus::ok || c >= given) continue;
      const Scalar v = ev.value(t, c);
      out += digits > 0 ? format_significant(v, digits) : format_roundtrip(v);
    }
    out += fmt::format(",{},{},{},{}", d.n_neighbors, d.n_same_side, format_significant(d.cond, 6), to_string(d.status));
    if (chain) out += "," + (d.fallback > 0 ? ev.fallback_schemes[static_cast<std::size_t>(d.fallback - 1)] : std::string());
    out += "\n";
  }
  return out;
}

template <int Dim, typename Scalar>
ParticleColumns evaluation_columns(const Evaluation<Dim, Scalar>& ev, const std::vector<Vec<Dim, Scalar>>& positions) {
  ParticleColumns c;
  const std::size_t n = ev.targets.size();
  const auto add = [&](const std::string& name, bool integer, const auto& value) { add_column(c, name, integer, n, value); };
  const char* axes[3] = {"x", "y", "z"};
  for (int a = 0; a < Dim; ++a) add(axes[a], false, [&](std::size_t t) { return positions[static_cast<std::size_t>(ev.targets[t])][a]; });
  add("index", true, [&](std::size_t t) { return ev.targets[t]; });
  for (std::size_t o = 0; o < ev.outputs.size(); ++o)
    add(ev.outputs[o].name, false, [&](std::size_t t) {
      const auto& d = ev.diagnostics[t];
      const std::size_t given = d.fallback > 0 ? ev.fallback_outputs[static_cast<std::size_t>(d.fallback - 1)] : ev.outputs.size();
      return d.status == SolveStatus::ok && o < given ? ev.value(t, o) : std::numeric_limits<Scalar>::quiet_NaN();
    });
  add("n_neighbors", true, [&](std::size_t t) { return ev.diagnostics[t].n_neighbors; });
  add("n_same_side", true, [&](std::size_t t) { return ev.diagnostics[t].n_same_side; });
  add("cond", false, [&](std::size_t t) { return ev.diagnostics[t].cond; });
  add("status", true, [&](std::size_t t) { return static_cast<int>(ev.diagnostics[t].status); });
  if (!ev.fallback_schemes.empty()) add("fallback", true, [&](std::size_t t) { return ev.diagnostics[t].fallback; });
  return c;
}

namespace {

template <typename Scalar>
std::string why_not_ok(const Diagnostics<Scalar>& d) {
  std::string why;
  if (d.status == SolveStatus::singular && d.n_used < d.n_unknowns)
    why = fmt::format("{} particles in the neighbour subset for {} unknowns", d.n_used, d.n_unknowns);
  else if (d.status == SolveStatus::singular)
    why = fmt::format("rank-deficient {}x{} system over {} particles", d.n_unknowns, d.n_unknowns, d.n_used);
  else
    why = fmt::format("condition number {} above the threshold", format_significant(d.cond, 3));
  return std::string(to_string(d.status)) + " (" + why + ")";
}

}  // namespace

template <int Dim, typename Scalar>
std::string describe_failures(const Evaluation<Dim, Scalar>& ev, std::size_t max_lines) {
  std::string out;
  std::size_t shown = 0, total = 0;
  for (std::size_t t = 0; t < ev.targets.size(); ++t) {
    const auto& d = ev.diagnostics[t];
    if (d.status == SolveStatus::ok) continue;
    ++total;
    if (shown >= max_lines) continue;
    ++shown;
    out += fmt::format("particle {}: {}\n", ev.targets[t], why_not_ok(d));
  }
  if (total > shown) out += fmt::format("... and {} more\n", total - shown);
  return out;
}

template <int Dim, typename Scalar>
std::string describe_fallbacks(const Evaluation<Dim, Scalar>& ev, std::size_t max_lines) {
  std::string out;
  std::size_t shown = 0, total = 0;
  std::vector<std::size_t> per_scheme(ev.fallback_schemes.size());
  for (std::size_t t = 0; t < ev.targets.size(); ++t) {
    const auto& d = ev.diagnostics[t];
    if (d.fallback == 0) continue;
    ++total;
    ++per_scheme[static_cast<std::size_t>(d.fallback - 1)];
    if (shown >= max_lines) continue;
    ++shown;
    out += fmt::format("particle {}: {}; {}, cond {}\n", ev.targets[t], why_not_ok(ev.primary[t]),
                       ev.fallback_schemes[static_cast<std::size_t>(d.fallback - 1)], format_significant(d.cond, 3));
  }
  if (total > shown) out += fmt::format("... and {} more\n", total - shown);
  std::string counts;
  for (std::size_t k = 0; k < per_scheme.size(); ++k)
    if (per_scheme[k] > 0) counts += fmt::format("{}{} {}", counts.empty() ? "" : ", ", ev.fallback_schemes[k], per_scheme[k]);
  return out + "fallbacks used: " + counts + "\n";
}

template ParticleColumns evaluation_columns<1, double>(const Evaluation<1, double>&, const std::vector<Vec<1, double>>&);
template ParticleColumns evaluation_columns<2, double>(const Evaluation<2, double>&, const std::vector<Vec<2, double>>&);
template ParticleColumns evaluation_columns<3, double>(const Evaluation<3, double>&, const std::vector<Vec<3, double>>&);
template ParticleColumns evaluation_columns<1, Real>(const Evaluation<1, Real>&, const std::vector<Vec<1, Real>>&);
template ParticleColumns evaluation_columns<2, Real>(const Evaluation<2, Real>&, const std::vector<Vec<2, Real>>&);
template ParticleColumns evaluation_columns<3, Real>(const Evaluation<3, Real>&, const std::vector<Vec<3, Real>>&);
template std::string format_evaluation_csv<1, double>(const Evaluation<1, double>&, int);
template std::string format_evaluation_csv<2, double>(const Evaluation<2, double>&, int);
template std::string format_evaluation_csv<3, double>(const Evaluation<3, double>&, int);
template std::string format_evaluation_csv<1, Real>(const Evaluation<1, Real>&, int);
template std::string format_evaluation_csv<2, Real>(const Evaluation<2, Real>&, int);
template std::string format_evaluation_csv<3, Real>(const Evaluation<3, Real>&, int);
template std::string describe_failures<1, double>(const Evaluation<1, double>&, std::size_t);
template std::string describe_fallbacks<1, double>(const Evaluation<1, double>&, std::size_t);
template std::string describe_failures<2, double>(const Evaluation<2, double>&, std::size_t);
template std::string describe_fallbacks<2, double>(const Evaluation<2, double>&, std::size_t);
template std::string describe_failures<3, double>(const Evaluation<3, double>&, std::size_t);
template std::string describe_fallbacks<3, double>(const Evaluation<3, double>&, std::size_t);
template std::string describe_failures<1, Real>(const Evaluation<1, Real>&, std::size_t);
template std::string describe_fallbacks<1, Real>(const Evaluation<1, Real>&, std::size_t);
template std::string describe_failures<2, Real>(const Evaluation<2, Real>&, std::size_t);
template std::string describe_fallbacks<2, Real>(const Evaluation<2, Real>&, std::size_t);
template std::string describe_failures<3, Real>(const Evaluation<3, Real>&, std::size_t);
template std::string describe_fallbacks<3, Real>(const Evaluation<3, Real>&, std::size_t);

}  // namespace mfv::verify
