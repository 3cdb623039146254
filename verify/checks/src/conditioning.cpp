#include "mfv/verify/checks/conditioning.hpp"

#include "common.hpp"

#include "mfv/batch/batch.hpp"
#include "mfv/core/format.hpp"
#include "mfv/kernels/kernel.hpp"
#include "mfv/schemes/scheme.hpp"

#include <fmt/format.h>

#include <cmath>
#include <limits>
#include <optional>
#include <string>

namespace mfv::verify {

namespace {

constexpr Real kA = 0.5L;  ///< the x pair at (+-a, 0)

/// The known condition number of the layout (the formula of conditioning.hpp).
Real known_cond(Real b) { return kA * kA * (2 - 1.5L * kA) / (b * b * (2 - 1.5L * b)); }

/// b with known_cond(b) = target, by Newton's method on b^2 (2 - 1.5 b) = a^2 (2 - 1.5 a) / target.
Real b_for(Real target) {
  const Real rhs = kA * kA * (2 - 1.5L * kA) / target;
  Real b = std::sqrt(rhs / 2);
  for (int k = 0; k < 8; ++k) b -= (b * b * (2 - 1.5L * b) - rhs) / (4 * b - 4.5L * b * b);
  return b;
}

template <typename Scalar>
ParticleSet<2, Scalar> layout(std::optional<Scalar> b) {
  ParticleSet<2, Scalar> p;
  p.add({Scalar(0), Scalar(0)}, Scalar(1));
  p.add({Scalar(kA), Scalar(0)}, Scalar(1));
  p.add({-Scalar(kA), Scalar(0)}, Scalar(1));
  if (b) {
    p.add({Scalar(0), *b}, Scalar(1));
    p.add({Scalar(0), -*b}, Scalar(1));
  }
  p.set_field("f");
  return p;
}

struct Target {
  const char* name;
  double factor;      ///< of the threshold (or the rank limit)
  bool rank_limit;    ///< relative to 1 / (Dim eps) instead of 1 / sqrt(eps)
  SolveStatus expect;
};

constexpr Target kTargets[] = {{"half-threshold", 0.5, false, SolveStatus::ok},
                               {"twice-threshold", 2, false, SolveStatus::ill_conditioned},
                               {"half-rank-limit", 0.5, true, SolveStatus::ill_conditioned},
                               {"twice-rank-limit", 2, true, SolveStatus::singular}};

/// One path on one layout: status and condition number at particle 0 against the expectation.
template <typename Scalar>
CheckResult judge(const std::string& path, const char* target, const Diagnostics<Scalar>& d, SolveStatus expect,
                  std::optional<Real> known, const std::string& limit, const Tolerance& tol) {
  CheckResult r;
  r.id = "conditioning/" + path + "/" + target;
  r.type = "conditioning";
  r.scheme = "cspm";
  r.kernel = "cubic";
  r.dimension = 2;
  r.n_particles = 1;
  const Real eps = std::numeric_limits<Scalar>::epsilon();
  const Real cond = static_cast<Real>(d.cond);
  const std::string known_text = known ? format_significant(*known, 6) : std::string("infinite");
  const double ratio =
      known && d.status != SolveStatus::singular ? detail::ratio_of(std::fabs(cond / *known - 1), Real(tol.relative) * eps) : 0;
  r.worst_ratio = ratio;
  const bool status_ok = d.status == expect;
  r.status = status_ok && ratio <= 1 ? CheckStatus::pass : CheckStatus::fail;
  const std::string what = fmt::format("cspm ({}) at a condition number of {} (known), {}", path, known_text, limit);
  if (!status_ok)
    r.message = fmt::format("{}: status {}, expected {} (reported condition number {})", what, to_string(d.status), to_string(expect),
                            format_significant(cond, 6));
  else if (ratio > 1)
    r.message = fmt::format("{}: reported condition number {}, off by {} of the tolerance", what, format_significant(cond, 8),
                            format_significant(ratio, 3));
  else
    r.message = fmt::format("{}: {} as expected{}", what, to_string(d.status),
                            d.status == SolveStatus::singular ? std::string()
                                                              : fmt::format(", condition number to {:.3g} of the tolerance", ratio));
  return r;
}

template <typename Scalar>
void run_path(const std::string& path, bool batch, const Tolerance& tol, std::vector<CheckResult>& out) {
  const Kernel kernel = Kernel::from_name("cubic");
  const Scalar eps = std::numeric_limits<Scalar>::epsilon();
  // The documented defaults (docs/design.md, "Contracts"), stated here, not read from the library.
  const Scalar threshold = Scalar(1) / std::sqrt(eps), rank_limit = Scalar(1) / (Scalar(2) * eps);
  const auto at_origin = [&](const ParticleSet<2, Scalar>& p) {
    if (batch) {
      const BatchGrid<2, Scalar> grid(p, Scalar(kernel.support()));
      return evaluate_batch<2, Scalar>("cspm", grid, p.field("f"), kernel, Scalar(1), default_cond_max<Scalar>()).diagnostics[0];
    }
    EvaluationRequest request;
    request.targets = {0};
    const auto scheme = make_scheme<2, Scalar>("cspm");
    return evaluate<2, Scalar>(*scheme, p, kernel, Scalar(1), request, default_cond_max<Scalar>()).diagnostics[0];
  };
  const std::string threshold_text = "threshold " + format_significant(static_cast<Real>(threshold), 3),
                    rank_text = "rank limit " + format_significant(static_cast<Real>(rank_limit), 3);
  for (const auto& t : kTargets) {
    const Real goal = static_cast<Real>(t.rank_limit ? rank_limit : threshold) * Real(t.factor);
    const Scalar b = static_cast<Scalar>(b_for(goal));
    out.push_back(judge<Scalar>(path, t.name, at_origin(layout<Scalar>(b)), t.expect, known_cond(static_cast<Real>(b)),
                                t.rank_limit ? rank_text : threshold_text, tol));
  }
  out.push_back(judge<Scalar>(path, "collinear", at_origin(layout<Scalar>(std::nullopt)), SolveStatus::singular, std::nullopt,
                              rank_text, tol));
}

}  // namespace

std::vector<CheckResult> conditioning_checks(const Tolerance& tol) {
  std::vector<CheckResult> out;
  run_path<Real>("long-double", false, tol, out);
  run_path<double>("double-generic", false, tol, out);
  run_path<double>("double-batch", true, tol, out);
  return out;
}

}  // namespace mfv::verify
