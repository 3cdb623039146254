#include "mfv/verify/history/history.hpp"

#include "mfv/core/error.hpp"
#include "mfv/core/file.hpp"
#include "mfv/verify/reports/markdown_html.hpp"
#include "mfv/verify/reports/plots.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <limits>
#include <map>
#include <set>

namespace mfv::verify::history {

namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

/// A scheme's convergence checks are drawn one line each up to this many; beyond, their least,
/// median and largest observed order.
constexpr std::size_t kOrderLines = 8;

std::string run_label(const Run& r) {
  std::string s = r.commit.substr(0, 8);
  if (!r.label.empty()) s += " " + r.label;
  return s;
}

std::string cell(const std::string& s) {
  std::string o;
  for (const char c : s) o += c == '|' ? std::string("\\|") : std::string(1, c);
  return o;
}

Series line(const std::string& title, std::size_t n) {
  Series s;
  s.title = title;
  for (std::size_t i = 0; i < n; ++i) s.x.push_back(static_cast<double>(i));
  s.y.assign(n, kNaN);
  return s;
}

double median(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  const std::size_t n = v.size();
  return n % 2 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]);
}

}  // namespace

std::string runs_table(const std::vector<Run>& runs) {
  std::size_t wc = 6, wl = 5, ws = 5;
  for (const auto& r : runs) {
    wc = std::max(wc, std::min<std::size_t>(r.commit.size(), 12));
    wl = std::max(wl, r.label.size());
    ws = std::max(ws, r.suite.size());
  }
  std::string out = fmt::format("{:>4}  {:<20}  {:<{}}  {:<{}}  {:<{}}  {:>7}  {:>5}  {:>5}  {:>7}  {:>8}\n", "run", "date (UTC)", "commit", wc,
                                "label", wl, "suite", ws, "pass", "fail", "error", "skipped", "seconds");
  for (const auto& r : runs)
    out += fmt::format("{:>4}  {:<20}  {:<{}}  {:<{}}  {:<{}}  {:>7}  {:>5}  {:>5}  {:>7}  {:>8}\n", r.id, r.date_utc, r.commit.substr(0, 12), wc,
                       r.label, wl, r.suite, ws, r.pass, r.fail, r.error, r.skipped,
                       r.seconds ? fmt::format("{:.2f}", *r.seconds) : std::string("-"));
  return out;
}

HistoryReport write_history_report(const Database& db, const std::string& out_dir, const std::string& suite, const ComparePolicy& policy,
                                   const std::string& command) {
  const auto all = db.runs(suite);
  std::set<std::string> suites;
  for (const auto& r : all) suites.insert(r.suite);
  if (all.empty())
    throw InputError(suite.empty() ? db.path() + ": no run recorded (mfverify history record adds one)"
                                   : db.path() + ": no run of suite '" + suite + "' recorded");
  if (suites.size() > 1) {
    std::string list;
    for (const auto& s : suites) list += (list.empty() ? "" : ", ") + s;
    throw InputError(db.path() + ": runs of several suites (" + list + "): choose one with --suite");
  }
  const std::string name = *suites.begin();
  const std::size_t n = all.size();
  std::vector<std::string> labels;
  for (const auto& r : all) labels.push_back(run_label(r));

  std::filesystem::create_directories(out_dir);
  HistoryReport out;
  out.runs = n;
  std::string md, html;
  const auto figure = [&](const std::string& file, const std::string& caption) {
    md += "![" + caption + "](" + file + ")\n\n";
    html += "<figure>" + inline_svg(out_dir + "/" + file) + "<figcaption>" + xml_escape(caption) + "</figcaption></figure>\n";
    out.files.push_back(out_dir + "/" + file);
    ++out.plots;
  };
  const auto section = [&](const std::string& text) {
    md += text;
    html += markdown_to_html(text);
  };

  section(fmt::format("{} runs of suite `{}` recorded in `{}`, from {} (commit `{}`) to {} (commit `{}`), in the order of their dates.{}\n\n",
                      n, name, display_path(db.path()), all.front().date_utc, all.front().commit, all.back().date_utc, all.back().commit,
                      command.empty() ? std::string() : " Regenerate: `" + command + "`."));

  // Counts by status and the suite's time.
  std::vector<Series> counts{line("pass", n), line("fail", n), line("error", n), line("skipped", n)};
  Series seconds = line("", n);
  for (std::size_t i = 0; i < n; ++i) {
    counts[0].y[i] = static_cast<double>(all[i].pass);
    counts[1].y[i] = static_cast<double>(all[i].fail);
    counts[2].y[i] = static_cast<double>(all[i].error);
    counts[3].y[i] = static_cast<double>(all[i].skipped);
    seconds.y[i] = all[i].seconds.value_or(kNaN);
  }
  section("## Checks by status\n\n");
  plot_trend(out_dir + "/counts.svg", "checks by status, suite " + name, "checks", labels, counts, false);
  figure("counts.svg", "checks by status per run");
  section("## The suite's time\n\nWall time of the run (mfverify run), as recorded; machines differ between runs.\n\n");
  plot_trend(out_dir + "/seconds.svg", "wall time of the suite " + name, "seconds", labels, {seconds}, false);
  figure("seconds.svg", "wall time per run (s)");

  // Per scheme: the worst error / tolerance of its passing checks, and its convergence orders.
  std::vector<ResultsFile> results;
  for (const auto& r : all) results.push_back(db.results(r));
  std::map<std::string, Series> worst;
  std::map<std::string, std::map<std::string, std::vector<double>>> orders;  // scheme -> check id -> per run
  for (std::size_t i = 0; i < n; ++i)
    for (const auto& c : results[i].checks) {
      if (c.scheme.empty()) continue;
      if (c.status == "pass" && c.worst_ratio > 0 && c.worst_ratio <= 1) {  // (a check of a property not claimed passes above 1)
        auto& s = worst.try_emplace(c.scheme, line(c.scheme, n)).first->second;
        s.y[i] = std::isnan(s.y[i]) ? c.worst_ratio : std::max(s.y[i], c.worst_ratio);
      }
      if (c.observed_order && std::isfinite(*c.observed_order)) {
        auto& v = orders[c.scheme][c.id];
        v.resize(n, kNaN);
        v[i] = *c.observed_order;
      }
    }
  if (!worst.empty()) {
    std::vector<Series> series;
    for (auto& [scheme, s] : worst) series.push_back(std::move(s));
    section("## Worst error / tolerance per scheme\n\nThe largest worst error / tolerance among the scheme's passing checks of "
            "claimed properties in each run (1 is the tolerance; the checks of properties a scheme does not claim pass above it and "
            "are left out; compare's drift is a growth of one check's own ratio).\n\n");
    plot_trend(out_dir + "/worst-ratio.svg", "worst error / tolerance of passing checks", "worst error / tolerance", labels, series, true);
    figure("worst-ratio.svg", "worst error / tolerance of the passing checks, per scheme");
  }
  if (!orders.empty()) {
    section(fmt::format("## Observed orders per scheme\n\nThe observed orders of the scheme's convergence checks (results format 3); "
                        "with more than {} checks their least, median and largest.\n\n",
                        kOrderLines));
    for (const auto& [scheme, by_id] : orders) {
      std::vector<Series> series;
      if (by_id.size() <= kOrderLines) {
        for (const auto& [id, v] : by_id) {
          Series s = line(id, n);
          for (std::size_t i = 0; i < n && i < v.size(); ++i) s.y[i] = v[i];
          series.push_back(std::move(s));
        }
      } else {
        Series lo = line("least", n), mid = line("median", n), hi = line("largest", n);
        for (std::size_t i = 0; i < n; ++i) {
          std::vector<double> at;
          for (const auto& [id, v] : by_id)
            if (i < v.size() && std::isfinite(v[i])) at.push_back(v[i]);
          if (at.empty()) continue;
          lo.y[i] = *std::min_element(at.begin(), at.end());
          hi.y[i] = *std::max_element(at.begin(), at.end());
          mid.y[i] = median(at);
        }
        series = {lo, mid, hi};
      }
      std::string file = "orders-" + scheme + ".svg";
      std::replace_if(file.begin(), file.end(), [](char c) { return !(std::isalnum(static_cast<unsigned char>(c)) || c == '-' || c == '.'); }, '_');
      plot_trend(out_dir + "/" + file, "observed orders, " + scheme, "observed order", labels, series, false);
      figure(file, fmt::format("observed orders of {}'s {} convergence checks", scheme, by_id.size()));
    }
  }

  // The runs, each against the one before.
  std::string table = "## Runs\n\n| run | date (UTC) | commit | label | pass | fail | error | skipped | seconds | against the run before |\n"
                      "|---|---|---|---|---|---|---|---|---|---|\n";
  for (std::size_t i = 0; i < n; ++i) {
    const auto& r = all[i];
    const std::string change = i == 0 ? "-" : comparison_summary(compare_results(results[i - 1], results[i], policy));
    table += fmt::format("| {} | {} | `{}` | {} | {} | {} | {} | {} | {} | {} |\n", r.id, r.date_utc, cell(r.commit.substr(0, 12)),
                         cell(r.label), r.pass, r.fail, r.error, r.skipped, r.seconds ? fmt::format("{:.2f}", *r.seconds) : "-",
                         cell(change));
  }
  section(table + fmt::format("\nThe last column is `mfverify compare` of the run before against this one (drift {}x, orders {}; {}).\n",
                              policy.drift, policy.order_shift, display_path(policy.source)));

  write_file_atomically(out_dir + "/index.md", md);
  write_file_atomically(out_dir + "/index.html", html_document("History of suite '" + name + "'", html));
  out.files.push_back(out_dir + "/index.md");
  out.files.push_back(out_dir + "/index.html");
  return out;
}

}  // namespace mfv::verify::history
