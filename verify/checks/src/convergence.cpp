#include "mfv/verify/checks/convergence.hpp"

#include "mfv/core/error.hpp"
#include "mfv/core/format.hpp"
#include "mfv/kernels/kernel.hpp"
#include "mfv/verify/schemes/registry.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <optional>
#include <set>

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
          const auto skip = [&](const std::string& id, const std::string& why) {
            if (!not_applicable) return;
            auto r = skipped_result(id, "convergence", Skip::not_applicable, why);
            r.case_name = c.name;
            r.kernel = kernel;
            r.scheme = sc.name;
            r.dimension = c.dimension;
            r.scheme_named_by_suite = !sc.added;
            not_applicable->push_back(std::move(r));
          };
          std::set<std::string> studied;  // columns of an earlier operator (brookshaw's lap is its derivatives' output)
          for (const Operator op : check->operators) {
            const std::string id = unit_id("convergence", c.name, kernel, sc.name) +
                                   (op == Operator::derivatives ? std::string() : std::string("/") + to_string(op));
            std::optional<OperatorOffer> offer;
            try {
              offer = operator_offer(sc.name, c.dimension, op);
            } catch (const UnsupportedError&) {
              skip(id, op == Operator::curl && c.dimension == 1
                           ? std::string("the curl needs two or three dimensions")
                           : fmt::format("the scheme does not offer the {}: it needs {}", to_string(op), operator_needs(op)));
              continue;
            }
            if (!offer) {
              skip(id, fmt::format("{} has no {}D", sc.name, c.dimension));
              break;
            }
            if (offer->kernel_order > k.smoothness()) {
              skip(id, fmt::format("{} needs a kernel with {} continuous derivatives; {} has {}", sc.name, offer->kernel_order, kernel,
                                   k.smoothness()));
              continue;
            }
            if (std::all_of(offer->columns.begin(), offer->columns.end(), [&](const std::string& q) { return studied.count(q) > 0; }))
              continue;
            studied.insert(offer->columns.begin(), offer->columns.end());
            StudySpec s;
            s.base = c;
            s.scheme = sc.name;
            s.kernel = kernel;
            s.op = op;
            s.field = check->field;
            s.components = check->components;
            s.levels = check->levels;
            s.fixed_h = check->fixed_h;
            s.decompose = check->decompose && op == Operator::derivatives;
            s.band = check->band;
            s.two_sided = check->two_sided;
            for (const auto& [name, order] : check->expected)  // each study its own columns' orders
              if (std::find(offer->columns.begin(), offer->columns.end(), name) != offer->columns.end()) s.expected[name] = order;
            out.push_back(s);
          }
          for (const auto& [name, order] : check->expected)
            if (!studied.empty() && !studied.count(name))
              throw InputError("convergence check: expected order given for '" + name + "', not an output of " + sc.name +
                               " or a column of the check's operators");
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
      ConvergenceNumbers n;
      n.observed = f.least_squares;
      n.observed_linf = f.least_squares_linf;
      n.expected = f.expected;
      n.band = r.spec.band;
      n.two_sided = f.two_sided;
      n.pairwise = f.pairwise;
      for (const auto& level : r.levels) {
        ConvergenceNumbers::Level l{level.dx, level.h, std::nan(""), std::nan(""), 0};
        const auto at = level.norms.find(cls);
        if (at != level.norms.end() && o < at->second.size()) {
          l.l2 = at->second[o].l2;
          l.linf = at->second[o].linf;
          l.particles = at->second[o].particles;
        }
        n.levels.push_back(l);
      }
      c.convergence = n;
      out.push_back(c);
    }
  return out;
}

}  // namespace mfv::verify
