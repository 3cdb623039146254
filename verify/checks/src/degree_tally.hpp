// Internal to the checks: the degree tallies of the reproduction and moment checks. Each
// particle's outcome (the lowest failing degree per output) is folded into its class's tally, in
// particle order, and each tally becomes one result per (class, output). Not installed.
#pragma once

#include "mfv/core/format.hpp"
#include "mfv/core/multi_index.hpp"
#include "mfv/core/types.hpp"
#include "mfv/verify/cases/setup.hpp"
#include "mfv/verify/checks/claims.hpp"
#include "mfv/verify/checks/result.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <limits>
#include <string>
#include <vector>

namespace mfv::verify::detail {

/// Per (class, output): the lowest failing degree and the worst ratio among claimed degrees.
struct Tally {
  int first_failure = std::numeric_limits<int>::max();
  double worst_ratio = 0;
  std::size_t particles = 0, not_evaluated = 0;
  std::string example;  ///< the first failure at the lowest failing degree
};

/// One result per (class the case judges, output): the achieved degree (one below the lowest
/// failing degree, or max_tested when none failed: a lower bound) against the claim (per class
/// when class_claims: the piecewise rule at interfaces), failing below the claim or when no
/// particle of the class could be evaluated.
template <int Dim>
void emit_degree_results(const std::string& type, const Setup<Dim>& s, const std::string& scheme_name,
                         const std::vector<Output<Dim>>& outputs, const Claims<Dim>& claims,
                         const std::vector<std::vector<Tally>>& tally, int max_tested, bool class_claims,
                         std::vector<CheckResult>& out) {
  for (const auto cls : s.spec.classes) {
    const auto ci = static_cast<std::size_t>(cls);
    for (std::size_t o = 0; o < outputs.size(); ++o) {
      const Tally& t = tally[ci][o];
      if (t.particles == 0) continue;  // the class does not occur in this case
      CheckResult r = class_result<Dim>(s, type, unit_id(type, s.spec.name, s.kernel.name(), scheme_name), scheme_name, cls,
                                        outputs[o].name);
      r.claimed = class_claims ? claims.for_class(o, cls) : claims.degree[o];
      r.n_particles = t.particles;
      r.n_not_evaluated = t.not_evaluated;
      r.worst_ratio = t.worst_ratio;
      if (t.not_evaluated == t.particles) {
        r.status = CheckStatus::fail;
        r.achieved = -1;
        r.message = fmt::format("no particle of class {} could be evaluated ({} singular or ill-conditioned)",
                                r.particle_class, t.not_evaluated);
        out.push_back(r);
        continue;
      }
      r.achieved = t.first_failure == std::numeric_limits<int>::max() ? max_tested : t.first_failure - 1;
      r.achieved_is_lower_bound = t.first_failure == std::numeric_limits<int>::max();
      if (r.achieved < r.claimed) {
        r.status = CheckStatus::fail;
        r.message = fmt::format("{} {}D {} {}: reproduces degree {}, claims {}: {} (worst error / tolerance of the class {})",
                                scheme_name, Dim, r.particle_class, r.derivative,
                                r.achieved < 0 ? std::string("none") : std::to_string(r.achieved), r.claimed, t.example,
                                format_significant(t.worst_ratio, 3));
      } else {
        r.better = r.achieved > r.claimed;
      }
      out.push_back(r);
    }
  }
}

/// What one particle contributes to the tallies of its class.
struct Outcome {
  bool evaluated = false;
  std::vector<int> first_failure;  ///< per output
  std::vector<double> worst_ratio;
  std::vector<std::string> example;
  explicit Outcome(std::size_t n) : first_failure(n, std::numeric_limits<int>::max()), worst_ratio(n, 0), example(n) {}
};

/// Folds per-particle outcomes into per-class tallies, in particle order: the example a class
/// keeps for an output is that of the lowest-index particle at the lowest failing degree (so it
/// does not depend on the thread count). describe(n, o) gives the example of outcomes[n] for
/// output o; it is called only for the examples kept along the way.
template <typename Describe>
void fold(const std::vector<Outcome>& outcomes, const std::vector<ParticleClass>& classes, const std::vector<Index>& which,
          std::vector<std::vector<Tally>>& tally, const Describe& describe) {
  for (std::size_t n = 0; n < which.size(); ++n) {
    const auto& oc = outcomes[n];
    auto& tc = tally[static_cast<std::size_t>(classes[which[n]])];
    for (std::size_t o = 0; o < tc.size(); ++o) {
      ++tc[o].particles;
      if (!oc.evaluated) {
        ++tc[o].not_evaluated;
        continue;
      }
      tc[o].worst_ratio = std::max(tc[o].worst_ratio, oc.worst_ratio[o]);
      if (oc.first_failure[o] < tc[o].first_failure) {
        tc[o].first_failure = oc.first_failure[o];
        tc[o].example = describe(n, o);
      }
    }
  }
}

/// fold() with the examples the outcomes carry.
inline void fold(const std::vector<Outcome>& outcomes, const std::vector<ParticleClass>& classes, const std::vector<Index>& which,
          std::vector<std::vector<Tally>>& tally) {
  fold(outcomes, classes, which, tally, [&](std::size_t n, std::size_t o) { return outcomes[n].example[o]; });
}

}  // namespace mfv::verify::detail
