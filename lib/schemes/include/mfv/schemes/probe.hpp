// Effective weights of any linear scheme by probing: evaluate() on the unit field of each
// stencil entry (and on unit prior gradients). For schemes written against the Scheme interface
// that have no closed form for their weights (a user's black box): implement weights() as
//     return probe_weights(*this, stencil, out);
// Costs |N(i)| evaluations per particle.
#pragma once

#include "mfv/schemes/scheme.hpp"

#include <algorithm>
#include <vector>

namespace mfv {

template <int Dim, typename Scalar>
Diagnostics<Scalar> probe_weights(const Scheme<Dim, Scalar>& scheme, const Stencil<Dim, Scalar>& st, Weights<Dim, Scalar>& w) {
  const auto n_out = scheme.outputs().size();
  w.reset(n_out, st.size());
  Index top = 0;
  for (const Index j : st.j) top = std::max(top, j);
  std::vector<Scalar> field(static_cast<std::size_t>(top) + 1, Scalar(0)), values(n_out);
  SchemeInput<Dim, Scalar> in{st, field, std::nullopt};
  if (scheme.needs_prior_gradient()) in.prior_gradient = Vec<Dim, Scalar>::Zero();
  Diagnostics<Scalar> worst;
  for (std::size_t k = 0; k < st.size(); ++k) {
    field[st.j[k]] = 1;
    const auto d = scheme.evaluate(in, values);
    field[st.j[k]] = 0;
    worst.cond = std::max(worst.cond, d.cond);
    worst.status = std::max(worst.status, d.status);
    if (d.status != SolveStatus::ok) return worst;
    for (std::size_t c = 0; c < n_out; ++c) w.at(c, k) = values[c];
  }
  if (scheme.needs_prior_gradient())
    for (int b = 0; b < Dim; ++b) {
      Vec<Dim, Scalar> g = Vec<Dim, Scalar>::Zero();
      g[b] = 1;
      in.prior_gradient = g;
      const auto d = scheme.evaluate(in, values);
      worst.status = std::max(worst.status, d.status);
      for (std::size_t c = 0; c < n_out; ++c) w.prior[c * Dim + static_cast<std::size_t>(b)] = values[c];
    }
  return worst;
}

}  // namespace mfv
