// The seed reproduced: Tables 1-4 and Figs. 3, 7, 9, 10 of Yan & Xu (2015) recomputed, next to
// what the paper printed or claimed, with the readings chosen and every discrepancy.
#pragma once

#include <string>
#include <vector>

namespace mfv::verify {

/// The numbers a report states (name -> value), so that a test can check they come from the run.
struct ReportFigures {
  std::vector<std::pair<std::string, double>> numbers;
  std::vector<std::string> files;  ///< every file written (plots, data, VTK, pages)
};

/// Writes out_dir/index.md, out_dir/index.html (self-contained: SVGs inlined), the SVG plots
/// (gnuplot), their data and scripts, and fig8.vtk. Throws InputError when gnuplot is missing.
ReportFigures write_seed_report(const std::string& out_dir, const std::string& published_path);

}  // namespace mfv::verify
