#include "mfv/verify/checks/neighbors.hpp"

#include "mfv/core/format.hpp"
#include "mfv/neighbors/neighbor_lists.hpp"

#include <fmt/format.h>
#include <fmt/ranges.h>

#include <algorithm>
#include <optional>

namespace mfv::verify {

namespace {

/// The first difference of two lists of particle i, described; nullopt when they are equal.
std::optional<std::string> first_difference(std::size_t i, std::span<const Index> got, std::span<const Index> want,
                                            const std::string& what) {
  if (std::equal(got.begin(), got.end(), want.begin(), want.end())) return std::nullopt;
  const bool same_content = std::is_permutation(got.begin(), got.end(), want.begin(), want.end());
  return fmt::format("particle {}: {} [{}] but the brute-force twin [{}]{}", i, what, fmt::join(got, ", "), fmt::join(want, ", "),
                     same_content ? " (the same particles in another order)" : "");
}

/// radii empty: one radius; else each particle's own with the mode's pair rule.
template <int Dim, typename Scalar>
CheckResult check_searches(const std::string& id, std::span<const Vec<Dim, Scalar>> points, Scalar radius,
                           std::span<const Scalar> radii, HMode mode) {
  const bool variable = !radii.empty();
  const auto twin = variable ? find_neighbors_brute_force<Dim, Scalar>(points, radii, mode)
                             : find_neighbors_brute_force<Dim, Scalar>(points, radius);
  const auto cells = variable ? find_neighbors<Dim, Scalar>(points, radii, mode) : find_neighbors<Dim, Scalar>(points, radius);
  // Every other particle as a target: the targeted search must give the same lists there and
  // none elsewhere.
  std::vector<Index> targets;
  for (std::size_t i = 0; i < points.size(); i += 2) targets.push_back(static_cast<Index>(i));
  const auto of = variable ? find_neighbors_of<Dim, Scalar>(points, radii, mode, targets)
                           : find_neighbors_of<Dim, Scalar>(points, radius, targets);
  CheckResult r;
  r.id = id;
  r.type = "neighbors";
  r.dimension = Dim;
  r.n_particles = points.size();
  std::optional<std::string> problem;
  if (cells.size() != points.size() || of.size() != points.size() || twin.size() != points.size())
    problem = fmt::format("lists for {} and {} particles, the twin {}, of {}", cells.size(), of.size(), twin.size(), points.size());
  std::size_t pairs = 0;
  for (std::size_t i = 0; !problem && i < points.size(); ++i) {
    const auto want = twin.of(i);
    pairs += want.size();
    if (!std::is_sorted(want.begin(), want.end()) || !std::binary_search(want.begin(), want.end(), static_cast<Index>(i)))
      problem = fmt::format("particle {}: the brute-force twin's list is not ascending or lacks the particle itself", i);
    if (!problem) problem = first_difference(i, cells.of(i), want, "find_neighbors gives");
    const bool target = i % 2 == 0;
    if (!problem && target) problem = first_difference(i, of.of(i), want, "find_neighbors_of gives");
    if (!problem && !target && !of.of(i).empty())
      problem = fmt::format("particle {}: find_neighbors_of gives a list for a particle that is not a target", i);
  }
  if (problem) {
    r.status = CheckStatus::fail;
    r.message = fmt::format("{}D {} neighbour search, {}: {}", Dim, id.substr(id.rfind('/') + 1),
                            variable ? fmt::format("per-particle radii ({})", to_string(mode))
                                     : "radius " + format_significant(static_cast<Real>(radius), 6),
                            *problem);
  } else {
    r.message = fmt::format("{} particles, {} pairs: the cell-list and targeted searches equal the brute-force twin, in order",
                            points.size(), pairs);
  }
  return r;
}

}  // namespace

template <int Dim>
std::vector<CheckResult> neighbors_check(const std::string& case_name, const std::string& kernel,
                                         const ParticleSet<Dim, Real>& particles, Real radius, const std::vector<Real>* radii,
                                         HMode mode) {
  std::vector<Vec<Dim, double>> rounded;
  for (const auto& x : particles.positions) rounded.push_back(x.template cast<double>());
  std::vector<double> rounded_radii;
  if (radii)
    for (const Real r : *radii) rounded_radii.push_back(static_cast<double>(r));
  const std::string prefix = "neighbors/" + case_name + "/" + kernel + "/";
  std::vector<CheckResult> out{
      check_searches<Dim, Real>(prefix + "long-double", particles.positions, radius,
                                radii ? std::span<const Real>(*radii) : std::span<const Real>(), mode),
      check_searches<Dim, double>(prefix + "double", rounded, static_cast<double>(radius), rounded_radii, mode)};
  for (auto& r : out) {
    r.case_name = case_name;
    r.kernel = kernel;
  }
  return out;
}

template std::vector<CheckResult> neighbors_check<1>(const std::string&, const std::string&, const ParticleSet<1, Real>&, Real,
                                                     const std::vector<Real>*, HMode);
template std::vector<CheckResult> neighbors_check<2>(const std::string&, const std::string&, const ParticleSet<2, Real>&, Real,
                                                     const std::vector<Real>*, HMode);
template std::vector<CheckResult> neighbors_check<3>(const std::string&, const std::string&, const ParticleSet<3, Real>&, Real,
                                                     const std::vector<Real>*, HMode);

}  // namespace mfv::verify
