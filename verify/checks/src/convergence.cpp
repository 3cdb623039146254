#include "mfv/verify/checks/convergence.hpp"

#include "mfv/core/error.hpp"
#include "mfv/core/format.hpp"
#include "mfv/kernels/kernel.hpp"
#include "mfv/particles/periodic.hpp"
#include "mfv/schemes/operator.hpp"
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
      c.status = f.within_band ? CheckStatus::pass : f.inconclusive ? CheckStatus::skipped : CheckStatus::fail;
      if (f.inconclusive) c.skip = Skip::inconclusive;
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

namespace {

/// A number given as an option's text (the message of the command line's numbers).
Real option_number(const std::string& option, const std::string& text) {
  const auto v = parse_number<Real>(trim(text));
  if (!v) throw InputError("option " + option + ": expected a finite number, got '" + text + "'");
  return *v;
}

}  // namespace

Suite converge_suite(const ConvergeSpec& o) {
  if (o.dim < 1 || o.dim > 3) throw InputError("--dim: expected 1, 2 or 3");
  if (o.count < 3) throw InputError("--count: expected at least 3 particles per axis");
  if (o.levels < 2 || o.levels > 12) throw InputError("--levels: expected 2..12");
  if (!(o.perturb >= 0 && o.perturb < 0.5)) throw InputError("--perturb: expected a fraction of dx in [0, 0.5)");
  if (!(o.support_over_dx > 0)) throw InputError("--support-over-dx: expected a positive number");
  if (!(o.band > 0)) throw InputError("--band: expected a positive width");
  (void)Kernel::from_name(o.kernel);  // InputError for an unknown kernel
  Suite suite;
  suite.name = "converge";
  suite.path = "mfverify converge";
  CaseSpec c;
  c.name = std::to_string(o.dim) + "d-lattice";
  c.generator = "lattice";
  c.dimension = o.dim;
  c.count.assign(static_cast<std::size_t>(o.dim), o.count);
  const Operator op = parse_operator(o.op);
  if (!o.periodic.empty()) {
    std::vector<std::string> names;
    for (std::size_t start = 0; start <= o.periodic.size();) {
      const std::size_t end = std::min(o.periodic.find(',', start), o.periodic.size());
      names.push_back(o.periodic.substr(start, end - start));
      start = end + 1;
    }
    try {
      c.periodic = periodic_axes(names, o.dim, "lattice");
    } catch (const InputError& e) {
      throw InputError(std::string("--periodic: ") + e.what() + " (expected e.g. x,y)");
    }
  }
  c.dx = !o.dx.empty() ? option_number("--dx", o.dx) : c.is_periodic() ? 1.0L / o.count : 1.0L / (o.count - 1);
  if (!(c.dx > 0)) throw InputError("--dx: expected a positive spacing");
  c.perturbation = o.perturb;
  c.seed = o.seed;
  if (!(o.grading >= 1) || o.grading > 2) throw InputError("--grading: expected a spacing ratio in [1, 2]");
  if (o.grading != 1 && c.is_periodic()) throw InputError("--grading: a graded lattice is not periodic");
  c.grading = static_cast<Real>(o.grading);
  if (!o.h_mode.empty()) {
    if (o.fixed_h) throw InputError("--h-mode: not with --fixed-h (per-particle h follows the spacing at every level)");
    c.h_per_particle = true;
    c.h_mode = parse_h_mode(o.h_mode, "option --h-mode");
  }
  c.kernels = {o.kernel};
  c.h_rule = CaseSpec::HRule::support_over_dx;
  c.h_value = o.support_over_dx;
  c.classes = all_particle_classes();
  ConvergenceCheck check;
  check.levels = o.levels;
  check.fixed_h = o.fixed_h;
  check.band = o.band;
  FieldSpec field;
  if (!o.split_x.empty() && operator_components(op, o.dim) > 1)
    throw InputError(fmt::format("--operator {}: not with --split-x (the vector field has no sides)", to_string(op)));
  if (!o.split_x.empty()) {
    InterfaceSpec i;
    i.type = "halfspace";
    i.normal.assign(static_cast<std::size_t>(o.dim), 0);
    i.normal[0] = 1;
    i.offset = option_number("--split-x", o.split_x);
    i.source = "--split-x";
    c.interface = i;
    if (o.side_field.empty()) throw InputError("--split-x: give the field per side with --side-field 0=EXPR --side-field 1=EXPR");
    for (const auto& sf : o.side_field) {
      const auto eq = sf.find('=');
      if (eq == std::string::npos || (sf.substr(0, eq) != "0" && sf.substr(0, eq) != "1"))
        throw InputError("--side-field '" + sf + "': expected S=EXPR with S 0 or 1");
      field.by_side[std::stoi(sf.substr(0, eq))] = sf.substr(eq + 1);
    }
    if (c.is_periodic()) throw InputError("--periodic: not with --split-x (an interface is not periodic)");
  } else if (operator_components(op, o.dim) > 1) {
    if (static_cast<int>(o.component.size()) != o.dim)
      throw InputError(fmt::format("--operator {}: give the vector field with --component EXPR, one per axis ({} of them), got {}",
                                   to_string(op), o.dim, o.component.size()));
    if (!o.field.empty() || !o.side_field.empty())
      throw InputError(fmt::format("--operator {}: the field is a vector (--component), not --field", to_string(op)));
    for (const auto& text : o.component) {
      FieldSpec f;
      f.everywhere = text;
      check.components.push_back(f);
    }
  } else {
    if (o.field.empty()) throw InputError("give the field with --field EXPR (or --split-x with --side-field)");
    if (!o.side_field.empty()) throw InputError("--side-field needs --split-x");
    if (!o.component.empty()) throw InputError("--component: only for --operator divergence or curl");
    field.everywhere = o.field;
  }
  check.field = field;
  check.operators = {op};
  suite.cases.push_back(c);
  SchemeSpec s;
  s.name = o.scheme;
  suite.schemes.push_back(s);
  suite.checks.push_back(check);

  return suite;
}

}  // namespace mfv::verify
