// Smoothing lengths: one h for every particle, or each particle's own h_j with the rule that
// makes one pair kernel of two (docs/mathematics.md, "Variable smoothing length").
//
//   gather   W_ij = W(x_j - x_i, h_i)                         (the default)
//   scatter  W_ij = W(x_j - x_i, h_j)
//   mean     W_ij = W(x_j - x_i, (h_i + h_j) / 2)
//   average  W_ij = (W(x_j - x_i, h_i) + W(x_j - x_i, h_j)) / 2
//
// Derivatives are those of the pair kernel with both h held fixed. j is a neighbour of i where
// the pair kernel's support holds it: |x_ij| < pair_radius(mode, r_i, r_j), r = kappa h the
// support radii (average: the larger). gather and scatter relations are not symmetric (j in
// N(i) need not mean i in N(j)); mean and average are.
#pragma once

#include "mfv/core/error.hpp"

#include <algorithm>
#include <string>
#include <string_view>

namespace mfv {

enum class HMode { gather, scatter, mean, average };

inline constexpr HMode all_h_modes[] = {HMode::gather, HMode::scatter, HMode::mean, HMode::average};

inline const char* to_string(HMode m) {
  switch (m) {
    case HMode::gather: return "gather";
    case HMode::scatter: return "scatter";
    case HMode::mean: return "mean";
    case HMode::average: return "average";
  }
  return "?";
}

/// The mode a name spells; InputError "WHERE: unknown h mode 'X' (...)" otherwise.
inline HMode parse_h_mode(std::string_view name, const std::string& where) {
  for (const HMode m : all_h_modes)
    if (name == to_string(m)) return m;
  throw InputError(where + ": unknown h mode '" + std::string(name) + "' (expected gather, scatter, mean or average)");
}

/// Whether i in N(j) whenever j in N(i) (mean, average).
inline bool symmetric(HMode m) { return m == HMode::mean || m == HMode::average; }

/// The support radius of the pair (i, j) from the particles' own support radii r_i, r_j. Every
/// neighbour search compares the squared distance with the square of exactly this value, so
/// they agree at the radius to the last bit; mean is (r_i + r_j) / 2, never above the larger.
template <typename Scalar>
Scalar pair_radius(HMode m, Scalar ri, Scalar rj) {
  switch (m) {
    case HMode::gather: return ri;
    case HMode::scatter: return rj;
    case HMode::mean: return (ri + rj) / 2;
    case HMode::average: return std::max(ri, rj);
  }
  return ri;
}

/// How an evaluation smooths: a uniform h, or the particle set's own h column (ParticleSet::h)
/// combined by `mode`. Converts from a number (uniform h, the mode unused).
template <typename Scalar>
struct Smoothing {
  Scalar h = 0;               ///< the uniform h; with per_particle only a nominal scale
  bool per_particle = false;  ///< h_j = ParticleSet::h[j]
  HMode mode = HMode::gather;

  Smoothing() = default;
  Smoothing(Scalar uniform) : h(uniform) {}  // NOLINT(google-explicit-constructor): a number is a uniform h
  static Smoothing variable(HMode m, Scalar nominal = 0) {
    Smoothing s(nominal);
    s.per_particle = true;
    s.mode = m;
    return s;
  }
};

}  // namespace mfv
