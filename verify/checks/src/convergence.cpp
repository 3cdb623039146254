#include "mfv/verify/checks/convergence.hpp"

#include "mfv/core/error.hpp"
#include "mfv/core/format.hpp"
#include "mfv/kernels/kernel.hpp"
#include "mfv/verify/schemes/registry.hpp"

#include <fmt/format.h>

#include <cmath>

namespace mfv::verify {

std::vector<StudySpec> convergence_studies(const Suite& suite, std::vector<CheckResult>* not_applicable) {
  std::vector<StudySpec> out;
  for (const auto& spec : suite.checks) {
    const auto* check = std::get_if<ConvergenceCheck>(&spec);
    if (!check) continue;
    for (const auto& c : suite.cases) {
      if (!any_glob(check->cases, c.name)) continue;
      if (c.generator != "lattice") throw InputError("convergence check: case '" + c.name + "' is not a lattice");
      for (const auto& kernel : c.kernels) {
        if (!any_glob(check->kernels, kernel)) continue;
        for (const auto& sc : suite.schemes) {
          if (!any_glob(check->schemes, sc.name)) continue;
          const auto k = Kernel::from_name(kernel);
          const auto order = kernel_order_of(sc.name, c.dimension);
          if (!order || *order > k.smoothness()) {
            if (not_applicable) {
              auto r = skipped_result(unit_id("convergence", c.name, kernel, sc.name), "convergence", Skip::not_applicable,
                                      !order ? fmt::format("{} has no {}D", sc.name, c.dimension)
                                             : fmt::format("{} needs a kernel with {} continuous derivatives; {} has {}", sc.name,
                                                           *order, kernel, k.smoothness()));
              r.case_name = c.name;
              r.kernel = kernel;
              r.scheme = sc.name;
              r.dimension = c.dimension;
              r.scheme_named_by_suite = !sc.added;
              not_applicable->push_back(std::move(r));
            }
            continue;
          }
          StudySpec s;
          s.base = c;
          s.scheme = sc.name;
          s.kernel = kernel;
          s.field = check->field;
          s.levels = check->levels;
          s.fixed_h = check->fixed_h;
          s.decompose = check->decompose;
          s.band = check->band;
          s.two_sided = check->two_sided;
          s.expected = check->expected;
          out.push_back(s);
        }
      }
    }
  }
  return out;
}

std::vector<CheckResult> convergence_checks(const StudyResult& r) {
  std::vector<CheckResult> out;
  for (const auto& [cls, fits] : r.orders)
    for (std::size_t o = 0; o < fits.size(); ++o) {
      CheckResult c;
      c.type = "convergence";
      c.case_name = r.spec.base.name;
      c.kernel = r.spec.kernel;
      c.scheme = r.spec.scheme;
      c.particle_class = to_string(cls);
      c.derivative = r.outputs[o];
      c.dimension = r.dimension;
      c.id = fmt::format("convergence/{}/{}/{}/{}/{}", c.case_name, c.kernel, c.scheme, c.particle_class, c.derivative);
      const auto& f = fits[o];
      c.status = f.within_band ? CheckStatus::pass : CheckStatus::fail;
      // |observed - expected| / band, or its shortfall only where the band is one-sided: > 1 exactly
      // when the order is outside its band.
      c.worst_ratio = std::isnan(f.least_squares) ? 0
                      : f.two_sided          ? std::fabs(f.least_squares - f.expected) / r.spec.band
                                             : std::max(0.0, f.expected - f.least_squares) / r.spec.band;
      c.message = fmt::format("{} {}D {} {}: order {} (L2, levels {}; Linf {}), expected {}{}", c.scheme, c.dimension,
                              c.particle_class, c.derivative,
                              std::isnan(f.least_squares) ? std::string("-") : format_significant(f.least_squares, 3),
                              f.n_used >= 2 ? fmt::format("{}..{}", f.first_level, r.levels.size() - 1) : std::string("none fitted"),
                              std::isnan(f.least_squares_linf) ? std::string("-") : format_significant(f.least_squares_linf, 3),
                              f.two_sided ? fmt::format("{:g} +- {:g}", f.expected, r.spec.band)
                                          : fmt::format("at least {:g} - {:g}", f.expected, r.spec.band),
                              f.why.empty() ? "" : " (" + f.why + ")");
      out.push_back(c);
    }
  return out;
}

}  // namespace mfv::verify
