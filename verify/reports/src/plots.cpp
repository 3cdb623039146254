#include "mfv/verify/reports/plots.hpp"

#include "mfv/core/error.hpp"
#include "mfv/core/file.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <filesystem>

namespace mfv::verify {

namespace {

namespace fs = std::filesystem;

std::string quoted(const std::string& s) {
  std::string out = "'";
  for (const char c : s) out += c == '\'' ? std::string("''") : std::string(1, c);
  return out + "'";
}

/// A label or title: printed literally (underscores in names like d_xx are not subscripts).
std::string text(const std::string& s) { return quoted(s) + " noenhanced"; }

std::string shell_quoted(const std::string& s) {
  std::string out = "'";
  for (const char c : s) out += c == '\'' ? std::string("'\\''") : std::string(1, c);
  return out + "'";
}

/// Writes the script next to the SVG and runs gnuplot on it in the SVG's directory, so that the
/// script and its data files (named relative to it) can be rerun where they lie. The gnuplot log
/// is kept only when gnuplot fails.
void run_gnuplot(const std::string& svg, const std::string& script_body) {
  if (!gnuplot_available()) throw InputError("gnuplot is not installed (apt-get install gnuplot-nox): cannot draw " + svg);
  const fs::path base = fs::path(svg).replace_extension("");
  const fs::path dir = base.parent_path().empty() ? fs::path(".") : base.parent_path();
  const std::string name = base.filename().string();
  const std::string script = base.string() + ".gp", log = base.string() + ".gp.log";
  const std::string tmp = svg + ".part";
  std::string script_text = "set terminal svg size 720,480 dynamic enhanced font 'sans,11' background rgb 'white'\n";
  script_text += "set output " + quoted(name + ".svg.part") + "\n" + script_body + "unset output\n";
  write_file_atomically(script, script_text);
  const std::string cmd =
      "cd " + shell_quoted(dir.string()) + " && gnuplot " + shell_quoted(name + ".gp") + " > /dev/null 2> " + shell_quoted(name + ".gp.log");
  const int status = std::system(cmd.c_str());
  std::error_code ec;
  if (status != 0 || !fs::exists(tmp, ec) || fs::file_size(tmp, ec) == 0) {
    fs::remove(tmp, ec);
    throw InputError("gnuplot failed on " + script + " (see " + log + ")");
  }
  fs::remove(log, ec);
  fs::rename(tmp, svg, ec);
  if (ec) throw InputError("cannot write " + svg + ": " + ec.message());
}

/// Appends the data as a gnuplot datablock to `blocks` (the script carries its data: one .gp file
/// per plot reproduces it); returns the block's name.
std::string datablock(std::string& blocks, const std::string& content) {
  const std::string name = "$d" + std::to_string(std::count(blocks.begin(), blocks.end(), '$'));
  blocks += name + " << EOD\n" + content + "EOD\n";
  return name;
}

/// The plot command of the series, their data appended to `blocks`: points whose y is not finite
/// (or, when positive_only, not positive) are left out.
std::string plot_command(std::string& blocks, const std::vector<Series>& series, bool positive_only) {
  std::string plot = "plot ";
  for (std::size_t k = 0; k < series.size(); ++k) {
    std::string data;
    for (std::size_t i = 0; i < series[k].x.size(); ++i)
      if (std::isfinite(series[k].y[i]) && (!positive_only || series[k].y[i] > 0))
        data += fmt::format("{:.17g} {:.17g}\n", series[k].x[i], series[k].y[i]);
    if (data.empty()) data = "nan nan\n";
    const std::string file = datablock(blocks, data);
    plot += (k ? ", " : "") + file + " using 1:2 with " + series[k].style +
            (series[k].title.empty() ? std::string(" notitle") : " title " + text(series[k].title));
  }
  return plot;
}

}  // namespace

bool gnuplot_available() {
  static const bool ok = std::system("command -v gnuplot > /dev/null 2>&1") == 0;
  return ok;
}

void plot_loglog(const std::string& svg, const std::string& title, const std::string& xlabel, const std::string& ylabel,
                 const std::vector<Series>& series) {
  std::string blocks;
  std::string body = "set logscale xy\nset format x '%g'\nset format y '10^{%L}'\nset key outside right top width -4\nset grid\n";
  body += "set title " + text(title) + "\nset xlabel " + text(xlabel) + "\nset ylabel " + text(ylabel) + "\n";
  const std::string plot = plot_command(blocks, series, true);  // (appends the data blocks first)
  run_gnuplot(svg, blocks + body + plot + "\n");
}

void plot_trend(const std::string& svg, const std::string& title, const std::string& ylabel, const std::vector<std::string>& labels,
                const std::vector<Series>& series, bool log_y) {
  std::string blocks;
  std::string body = "set key outside right top width -4\nset grid\nset xtics rotate by -45 font ',9' noenhanced\n";
  body += log_y ? "set logscale y\nset format y '10^{%L}'\n" : "set format y '%g'\n";
  body += fmt::format("set xrange [-0.5:{}]\n", static_cast<double>(labels.size()) - 0.5);
  std::string tics = "set xtics (";
  for (std::size_t i = 0; i < labels.size(); ++i) tics += (i ? ", " : "") + quoted(labels[i]) + " " + std::to_string(i);
  body += tics + ")\nset title " + text(title) + "\nset ylabel " + text(ylabel) + "\n";
  const std::string plot = plot_command(blocks, series, log_y);  // (appends the data blocks first)
  run_gnuplot(svg, blocks + body + plot + "\n");
}

void plot_particle_map(const std::string& svg, const std::string& title, const std::vector<double>& x, const std::vector<double>& y,
                       const std::vector<double>& value, const std::string& colour_label) {
  std::string data;
  for (std::size_t i = 0; i < x.size(); ++i) data += fmt::format("{:.17g} {:.17g} {:.17g}\n", x[i], y[i], value[i]);
  std::string blocks;
  const std::string file = datablock(blocks, data);
  std::string body = "set size ratio -1\nset palette rgbformulae 33,13,10\nset key off\n";
  body += "set title " + text(title) + "\nset xlabel 'x'\nset ylabel 'y'\nset cblabel " + text(colour_label) + "\n";
  body += "plot " + file + " using 1:2:3 with points pt 7 ps 0.5 palette\n";
  run_gnuplot(svg, blocks + body);
}

void plot_heat_map(const std::string& svg, const std::string& title, const std::string& xlabel, const std::string& ylabel,
                   const std::vector<double>& xs, const std::vector<double>& ys, const std::vector<double>& values,
                   const std::string& colour_label) {
  std::string data;
  for (std::size_t iy = 0; iy < ys.size(); ++iy) {
    for (std::size_t ix = 0; ix < xs.size(); ++ix)
      data += fmt::format("{:.17g} {:.17g} {:.17g}\n", xs[ix], ys[iy], values[iy * xs.size() + ix]);
    data += "\n";
  }
  std::string blocks;
  const std::string file = datablock(blocks, data);
  std::string body = "set view map\nset palette rgbformulae 33,13,10\nset key off\n";
  body += "set title " + text(title) + "\nset xlabel " + text(xlabel) + "\nset ylabel " + text(ylabel) + "\nset cblabel " +
          text(colour_label) + "\n";
  body += "splot " + file + " using 1:2:3 with pm3d\n";
  run_gnuplot(svg, blocks + body);
}

void plot_histogram(const std::string& svg, const std::string& title, const std::string& xlabel, const std::vector<double>& values,
                    int bins, bool log10) {
  std::vector<double> v;
  for (const double x : values)
    if (std::isfinite(x) && (!log10 || x > 0)) v.push_back(log10 ? std::log10(x) : x);
  if (v.empty()) v.push_back(0);
  const auto [mn, mx] = std::minmax_element(v.begin(), v.end());
  const double lo = *mn, hi = *mx > *mn ? *mx : *mn + 1, width = (hi - lo) / bins;
  std::vector<int> count(static_cast<std::size_t>(bins), 0);
  for (const double x : v) ++count[static_cast<std::size_t>(std::min(bins - 1, static_cast<int>((x - lo) / width)))];
  std::string data;
  for (int b = 0; b < bins; ++b) data += fmt::format("{:.17g} {}\n", lo + (b + 0.5) * width, count[static_cast<std::size_t>(b)]);
  std::string blocks;
  const std::string file = datablock(blocks, data);
  std::string body = "set style fill solid 0.6\nset key off\nset grid ytics\nset boxwidth " + fmt::format("{:.17g}", width * 0.9) + "\n";
  body += "set title " + text(title) + "\nset xlabel " + text(log10 ? "log10 " + xlabel : xlabel) + "\nset ylabel 'particles'\n";
  body += "plot " + file + " using 1:2 with boxes\n";
  run_gnuplot(svg, blocks + body);
}

void write_vtk_points(const std::string& path, const std::string& title, const std::vector<std::vector<double>>& points,
                      const std::vector<std::pair<std::string, std::vector<double>>>& arrays) {
  std::string out = "# vtk DataFile Version 3.0\n" + title.substr(0, 255) + "\nASCII\nDATASET POLYDATA\n";
  out += fmt::format("POINTS {} double\n", points.size());
  for (const auto& p : points)
    out += fmt::format("{:.17g} {:.17g} {:.17g}\n", p.size() > 0 ? p[0] : 0.0, p.size() > 1 ? p[1] : 0.0, p.size() > 2 ? p[2] : 0.0);
  out += fmt::format("VERTICES {} {}\n", points.size(), 2 * points.size());
  for (std::size_t i = 0; i < points.size(); ++i) out += fmt::format("1 {}\n", i);
  out += fmt::format("POINT_DATA {}\n", points.size());
  for (const auto& [name, values] : arrays) {
    out += "SCALARS " + name + " double 1\nLOOKUP_TABLE default\n";
    for (const double v : values) out += fmt::format("{:.17g}\n", std::isfinite(v) ? v : 0.0);
  }
  write_file_atomically(path, out);
}

std::string inline_svg(const std::string& svg_path) {
  std::string s = read_file(svg_path);
  const auto start = s.find("<svg");
  return start == std::string::npos ? s : s.substr(start);
}

}  // namespace mfv::verify
