#include "commands.hpp"

#include "mfv/core/error.hpp"
#include "mfv/core/format.hpp"
#include "mfv/kernels/kernel.hpp"

#include <fmt/format.h>

#include <cstdio>

namespace mfv::cli {

void register_kernels(CLI::App& app, KernelsArgs& o) {
  auto* cmd = app.add_subcommand("kernels", "The kernels: support, smoothness, normalisation per dimension; --table: W and dW/dr");
  cmd->footer(
      "W(r, h) = alpha_d / h^d w(|r| / h); the profiles w(q), their supports (in units of h) and the\n"
      "constants alpha_d are in docs/mathematics.md, \"Kernels\" (the Wendland profiles differ between 1D\n"
      "and 2D/3D). --table prints, for h = 1, the value W and the radial derivative dW/dr (with\n"
      "respect to r = |x_j - x_i|; negative inside the support) at q = 0, 0.25, ..., the support, in\n"
      "every dimension, each number in the shortest form that reads back to the same long double: the\n"
      "numbers an outside implementation of a kernel can be compared with.");
  cmd->add_flag("--table", o.table, "W and dW/dr at q = 0, 0.25, ..., the support (h = 1)");
  cmd->add_option("--kernel", o.kernels, "kernel(s) to show (repeatable; default: all)");
  cmd->add_option("--dim", o.dims, "dimension(s) to show (repeatable; default: 1, 2, 3)");
}

namespace {

template <int Dim>
void table_rows(const Kernel& k, std::string& out) {
  out += fmt::format("{} {}D: alpha_d = {} (W(0) = {})\n", k.name(), Dim, format_roundtrip(k.normalisation<Dim, Real>()),
                     format_roundtrip(k.value<Dim, Real>(Vec<Dim, Real>::Zero(), Real(1))));
  out += fmt::format("  {:>5}  {:>28}  {:>28}\n", "q", "W", "dW/dr");
  for (int step = 0; step <= 4 * k.support(); ++step) {
    const Real q = Real(step) / 4;
    Vec<Dim, Real> r = Vec<Dim, Real>::Zero();
    r[0] = q;
    const auto d = k.derivatives<Dim, Real>(r, Real(1), 1);  // value, then d/dx_a with r along x: dW/dr
    const Real slope = d[1] == 0 ? Real(0) : d[1];  // 0, not -0, at the origin and beyond the support
    out += fmt::format("  {:>5}  {:>28}  {:>28}\n", format_roundtrip(q), format_roundtrip(d[0]), format_roundtrip(slope));
  }
}

}  // namespace

int kernels_command(const KernelsArgs& o) {
  const auto names = o.kernels.empty() ? Kernel::names() : o.kernels;
  std::vector<int> dims = o.dims.empty() ? std::vector<int>{1, 2, 3} : o.dims;
  for (const int d : dims)
    if (d < 1 || d > 3) throw InputError("option --dim: expected 1, 2 or 3, got " + std::to_string(d));
  std::string out;
  if (!o.table)
    out += fmt::format("{:<12} {:>7} {:>10} {:>26} {:>26} {:>26}\n", "kernel", "support", "smoothness", "alpha_1 h", "alpha_2 h^2",
                       "alpha_3 h^3");
  for (const auto& name : names) {
    const auto k = Kernel::from_name(name);
    if (!o.table) {
      out += fmt::format("{:<12} {:>6}h {:>10} {:>26} {:>26} {:>26}\n", k.name(), k.support(), "C" + std::to_string(k.smoothness()),
                         format_roundtrip(k.normalisation<1, Real>()), format_roundtrip(k.normalisation<2, Real>()),
                         format_roundtrip(k.normalisation<3, Real>()));
      continue;
    }
    for (const int d : dims) {
      if (d == 1) table_rows<1>(k, out);
      if (d == 2) table_rows<2>(k, out);
      if (d == 3) table_rows<3>(k, out);
    }
  }
  std::fputs(out.c_str(), stdout);
  return exit_code::ok;
}

}  // namespace mfv::cli
