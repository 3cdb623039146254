// Plots drawn by gnuplot (SVG), VTK PolyData for ParaView, and the self-contained HTML page that
// inlines the SVGs. gnuplot runs as a subprocess on a script written next to the plot, NAME.gp,
// which carries its data as datablocks: it stays, so that every figure can be inspected and
// redrawn (cd DIR && gnuplot NAME.gp writes NAME.svg.part).
#pragma once

#include <string>
#include <vector>

namespace mfv::verify {

struct Series {
  std::string title;  ///< empty: no key entry
  std::vector<double> x, y;
  std::string style = "linespoints pt 7 ps 0.6";  ///< gnuplot "with" clause
};

/// A log-log plot of series (e.g. error vs h with fitted and expected slopes).
void plot_loglog(const std::string& svg, const std::string& title, const std::string& xlabel, const std::string& ylabel,
                 const std::vector<Series>& series);

/// A trend over runs: series' x are the runs' positions 0, 1, ... labelled by `labels` on the x axis
/// (rotated); a logarithmic y axis when log_y. Points that are not finite (or not positive on a
/// log axis) are left out.
void plot_trend(const std::string& svg, const std::string& title, const std::string& ylabel, const std::vector<std::string>& labels,
                const std::vector<Series>& series, bool log_y);

/// Particles of a 2D set coloured by a value (an error map).
void plot_particle_map(const std::string& svg, const std::string& title, const std::vector<double>& x, const std::vector<double>& y,
                       const std::vector<double>& value, const std::string& colour_label);

/// A heat map of values on a grid xs x ys (values[iy * xs.size() + ix]).
void plot_heat_map(const std::string& svg, const std::string& title, const std::string& xlabel, const std::string& ylabel,
                   const std::vector<double>& xs, const std::vector<double>& ys, const std::vector<double>& values,
                   const std::string& colour_label);

/// A histogram of values in `bins` bins (log10 of the values when log10 is set).
void plot_histogram(const std::string& svg, const std::string& title, const std::string& xlabel, const std::vector<double>& values,
                    int bins, bool log10);

/// Legacy ASCII VTK PolyData: points (z = 0 in 2D) with one vertex each and named scalar arrays.
void write_vtk_points(const std::string& path, const std::string& title, const std::vector<std::vector<double>>& points,
                      const std::vector<std::pair<std::string, std::vector<double>>>& arrays);

/// The SVG text of a file without its XML prologue, for inlining in HTML.
std::string inline_svg(const std::string& svg_path);

/// Whether gnuplot can be run; the plotting functions throw InputError naming the fix otherwise.
bool gnuplot_available();

}  // namespace mfv::verify
