// The scheme interface and the built-in schemes (docs/mathematics.md, "Schemes").
//
// Every scheme is linear in the field values: D^a f(x_i) ~ sum_j phi_j^a(i) f_j. What each one
// reproduces exactly (polynomial degree p: exact for every polynomial of total degree <= p), on
// which neighbour set, is stated with it and returned by claimed_degree():
//
//   sph         value sum_N V_j f_j W_ij                       value: none (-1)
//               gradient sum_N V_j (f_j - f_i) grad_i W_ij     gradient: 0 (constants)
//   shepard     sum_N V_j f_j W_ij / sum_N V_j W_ij            value: 0
//   cspm        value = shepard; gradient solves B g = sum_N V_j (f_j - f_i) grad W_ij with
//               B[b][a] = sum_N V_j dW/dx_b r_a                value: 0, gradient: 1
//   dsph        Yan & Xu eq. 11, 12: other-side values replaced by the particle's own Taylor
//               data, f_j -> f_i (value) and f_j - f_i -> r_ij . g_i (gradient), g_i the prior
//               gradient read from the field's _x, _y, _z columns. With the exact prior:
//               value 0 and gradient 1 on each side (a jump across the interface is allowed).
//   dsph-fixed  the fixed point g_i = result (and f_i = result): shepard and cspm on S(i).
//               value: 0, gradient: 1 on each side, no prior needed.
//   rsphK       moment matching over N(i), tests D^t W and basis m_a for |t|, |a| <= K:
//               every D^a, |a| <= K: degree K (the field must be one polynomial on N(i)).
//   rdsphK      the same over S(i) only (Yan & Xu sec. 4): degree K on each side, any jump.
//
// The pair forms (x_ij = x_i - x_j, r = |x_ij|, sums over j != i; mfv/schemes/operator.hpp for
// how operators select outputs):
//   sph-sym     G_i = sum V_j (f_i + f_j) grad_i W_ij: d_x.. only, conservative, claim -1
//   brookshaw   lap = 2 sum V_j (f_i - f_j) (x_ij . grad_i W_ij) / r^2        claim 0
//   morris      the same with r^2 + eta^2, eta = 0.1 h                      claim 0
//   fatehi-manzari  lap = Bhat : sum 2 V_j e_ij (x) grad_i W_ij [(f_i - f_j)/r - e_ij . g_i],
//               g_i the CSPM gradient, Bhat exact for quadratics (Fatehi & Manzari 2011): claim 2
//   (sph's Laplacian sum V_j (f_j - f_i) lap W_ij is make_operator_scheme("sph", laplacian): 0)
//
// "On each side" means the field may be a different polynomial on every side label; "on N(i)"
// means it must be one polynomial across the support.
#pragma once

#include "mfv/core/multi_index.hpp"
#include "mfv/core/output.hpp"
#include "mfv/kernels/kernel.hpp"
#include "mfv/neighbors/neighbor_lists.hpp"
#include "mfv/particles/particle_set.hpp"
#include "mfv/schemes/moment_engine.hpp"
#include "mfv/schemes/stencil.hpp"

#include <algorithm>
#include <memory>
#include <optional>
#include <stdexcept>
#include <span>
#include <string>
#include <string_view>
#include <vector>

namespace mfv {

/// Per-particle diagnostics of one evaluation.
template <typename Scalar>
struct Diagnostics {
  int n_neighbors = 0;  ///< |N(i)|, i included
  int n_same_side = 0;  ///< |S(i)|, i included
  /// Largest 1-norm condition number of the (scaled) systems solved for this particle; 1 for
  /// sph and for a Shepard division; for the pair forms (sph-sym, brookshaw, morris, the sph
  /// Laplacian, fatehi-manzari) at least h^|a| sum_k |phi_k|, the amplification of round-off.
  Scalar cond = 1;
  SolveStatus status = SolveStatus::ok;
  int n_unknowns = 0;  ///< size of the system that decided the status (0: none solved)
  int n_used = 0;      ///< particles in that system's subset
  /// 0: the values are the scheme's own; k > 0: the scheme was singular or ill-conditioned here
  /// and the values (and the fields above) come from the k-th scheme of the lower-order
  /// fallback chain (EvaluationRequest::fallback, Evaluation::fallback_schemes).
  int fallback = 0;
};

/// What a scheme receives for one particle.
template <int Dim, typename Scalar>
struct SchemeInput {
  const Stencil<Dim, Scalar>& stencil;
  std::span<const Scalar> field;  ///< f_j for every particle j of the set
  /// The prior gradient g_i at the evaluation particle (schemes that need_prior_gradient()).
  std::optional<Vec<Dim, Scalar>> prior_gradient;
};

/// Effective weights of a linear scheme at one particle, in physical units:
///   D^a f(x_i) ~ sum_k phi(c, k) f(x_{j_k}) + sum_b prior(c, b) g_i[b]
/// for output c = D^a, stencil entry k, and (dsph only) the prior gradient g_i.
template <int Dim, typename Scalar>
struct Weights {
  std::size_t n_outputs = 0, n_stencil = 0;
  std::vector<Scalar> phi;    ///< phi[c * n_stencil + k]
  std::vector<Scalar> prior;  ///< prior[c * Dim + b]; zero for schemes without a prior

  void reset(std::size_t outputs, std::size_t stencil) {
    n_outputs = outputs;
    n_stencil = stencil;
    phi.assign(outputs * stencil, Scalar(0));
    prior.assign(outputs * static_cast<std::size_t>(Dim), Scalar(0));
  }
  Scalar& at(std::size_t c, std::size_t k) { return phi[c * n_stencil + k]; }
  Scalar at(std::size_t c, std::size_t k) const { return phi[c * n_stencil + k]; }
};

template <int Dim, typename Scalar>
class Scheme {
 public:
  virtual ~Scheme() = default;
  virtual std::string name() const = 0;
  /// What it estimates: derivatives D^a in canonical order, value first (an Output converts
  /// from a MultiIndex), and operator outputs such as "lap" (mfv/core/output.hpp).
  virtual std::vector<Output<Dim>> outputs() const = 0;
  /// Polynomial degree reproduced exactly for output o (-1: not even constants).
  virtual int claimed_degree(const Output<Dim>& o) const = 0;
  /// Whether claimed_degree holds for fields that are a different polynomial on each side
  /// (true) or only for one polynomial across the whole support (false).
  virtual bool piecewise_by_side() const = 0;
  /// Highest kernel derivative order used (the kernel must be at least this smooth).
  virtual int kernel_order() const = 0;
  virtual bool needs_prior_gradient() const { return false; }
  /// Whether its gradient conserves: sum_i V_i G(f)_i = 0 for every field (docs/mathematics.md,
  /// "Conservation"; e.g. sph-sym, the symmetric pair form).
  virtual bool conservative() const { return false; }
  /// The scheme whose divergence is minus the adjoint of this one's gradient,
  /// sum_i V_i u_i . G(f)_i + sum_i V_i f_i D(u)_i = 0 for all f, u (summation by parts), if it
  /// claims one ("sph" for sph-sym); empty otherwise.
  virtual std::string adjoint_divergence() const { return {}; }
  /// Writes outputs().size() values into out and returns the diagnostics (n_neighbors and
  /// n_same_side are filled in by the caller). Values are unspecified unless status is ok.
  virtual Diagnostics<Scalar> evaluate(const SchemeInput<Dim, Scalar>& in, std::span<Scalar> out) const = 0;
  /// evaluate() for n_fields fields on one stencil, given by their values there: values[f * m + k]
  /// is field f at stencil entry k (m = stencil.size()), priors[f] its prior gradient (read only
  /// by schemes that need_prior_gradient()); writes out[f * outputs().size() + o] and diag[f].
  /// The same bits as n_fields calls of evaluate(); this default makes those calls (with a field
  /// of the set that is zero off the stencil), the built-in schemes that solve systems build
  /// them once for all the fields (the moment checks' probes: one field per stencil entry).
  virtual void evaluate_fields(const Stencil<Dim, Scalar>& stencil, std::size_t n_fields, std::span<const Scalar> values,
                               std::span<const Vec<Dim, Scalar>> priors, std::span<Scalar> out,
                               std::span<Diagnostics<Scalar>> diag) const {
    check_fields_sizes(stencil, n_fields, values, priors, out, diag);
    const std::size_t m = stencil.size(), n_out = outputs().size();
    std::size_t n_set = 0;
    for (const Index j : stencil.j) n_set = std::max(n_set, static_cast<std::size_t>(j) + 1);
    std::vector<Scalar> field(n_set, Scalar(0));
    for (std::size_t f = 0; f < n_fields; ++f) {
      for (std::size_t k = 0; k < m; ++k) field[stencil.j[k]] = values[f * m + k];
      SchemeInput<Dim, Scalar> in{stencil, field, std::nullopt};
      if (needs_prior_gradient()) in.prior_gradient = priors[f];
      diag[f] = evaluate(in, out.subspan(f * n_out, n_out));
    }
  }
  /// The effective weights at the stencil's particle (same diagnostics as evaluate). Applied
  /// to a field they give evaluate()'s values up to round-off (the solve order differs).
  virtual Diagnostics<Scalar> weights(const Stencil<Dim, Scalar>& stencil, Weights<Dim, Scalar>& out) const = 0;

 protected:
  /// Throws std::invalid_argument unless the spans of evaluate_fields() hold n_fields fields.
  void check_fields_sizes(const Stencil<Dim, Scalar>& stencil, std::size_t n_fields, std::span<const Scalar> values,
                          std::span<const Vec<Dim, Scalar>> priors, std::span<Scalar> out,
                          std::span<Diagnostics<Scalar>> diag) const {
    if (values.size() < n_fields * stencil.size() || out.size() < n_fields * outputs().size() || diag.size() < n_fields ||
        (needs_prior_gradient() && priors.size() < n_fields))
      throw std::invalid_argument("evaluate_fields: the spans hold fewer than n_fields fields");
  }
};

/// Built-in scheme names: sph, shepard, cspm, dsph, dsph-fixed, rsph1..3, rdsph1..3, sph-sym,
/// brookshaw, morris, fatehi-manzari.
std::vector<std::string> scheme_names();

/// Creates a built-in scheme; throws InputError naming the known schemes.
template <int Dim, typename Scalar>
std::unique_ptr<Scheme<Dim, Scalar>> make_scheme(std::string_view name);

/// Throws UnsupportedError when the kernel is not smooth enough for the scheme.
void check_kernel_supports(const Kernel& kernel, int kernel_order, const std::string& scheme);

/// Status of a solved system against a condition-number threshold.
template <typename Scalar>
SolveStatus classify(bool singular, Scalar cond, Scalar cond_max);

/// Default threshold: 1 / sqrt(eps) of the scalar (3.0e9 in long double, 6.7e7 in double),
/// so that an accepted value keeps at least half of the scalar's significant digits.
template <typename Scalar>
Scalar default_cond_max();

/// Results of a scheme at a list of target particles.
template <int Dim, typename Scalar>
struct Evaluation {
  std::vector<Output<Dim>> outputs;
  std::vector<Index> targets;
  std::vector<Scalar> values;  ///< values[t * outputs.size() + c]
  std::vector<Diagnostics<Scalar>> diagnostics;
  /// The lower-order fallback chain, when one was requested (empty otherwise): a particle with
  /// diagnostics.fallback == k was evaluated by fallback_schemes[k - 1], whose outputs are the
  /// first fallback_outputs[k - 1] of `outputs` (the higher derivatives are NaN there), and
  /// primary[t] keeps what the requested scheme reported at that particle.
  std::vector<std::string> fallback_schemes;
  std::vector<std::size_t> fallback_outputs;
  std::vector<Diagnostics<Scalar>> primary;  ///< one per target when a chain was requested
  Scalar value(std::size_t t, std::size_t c) const { return values[t * outputs.size() + c]; }
  std::size_t n_not_ok() const;
  std::size_t n_fallback() const;  ///< particles whose values come from a fallback
};

/// What to do at a particle whose scheme is singular or ill-conditioned (docs/design.md,
/// "Contracts": only when asked for, always counted).
enum class Fallback {
  none,         ///< report it (no value)
  lower_order,  ///< try the same family one order lower, down to order 1 (lower_order_chain)
};

struct EvaluationRequest {
  std::string field = "f";
  std::vector<Index> targets;  ///< empty: every fluid particle (ParticleSet::wall); a wall target is an InputError
  Fallback fallback = Fallback::none;
};

/// The lower-order fallback chain of a built-in scheme: rsphK -> rsph(K-1), ..., rsph1 and
/// rdsphK -> rdsph(K-1), ..., rdsph1 (each one's outputs are a prefix of the one before: the
/// derivatives up to its order). Throws InputError for a scheme without one (sph, shepard, cspm,
/// dsph, dsph-fixed, rsph1, rdsph1, plugin schemes): their gradient systems have no lower order
/// that still estimates a gradient with first-order consistency.
template <int Dim, typename Scalar>
std::vector<std::unique_ptr<Scheme<Dim, Scalar>>> lower_order_chain(const std::string& scheme);

/// InputError unless every target is a particle of the set and not a wall particle (the check
/// evaluate makes, for a caller that splits the targets first).
template <int Dim, typename Scalar>
void check_targets(const ParticleSet<Dim, Scalar>& particles, std::span<const Index> targets);

/// Evaluates a scheme at the targets: checks the kernel, reads the field (and the prior
/// gradient columns when the scheme needs them; InputError if absent), builds each stencil and
/// classifies each particle's status against cond_max. The neighbour lists must come from a
/// search with radius kernel.support() * h (per-particle h: find_neighbors_for, stencil.hpp). A
/// number is a uniform h; Smoothing::variable(mode) uses the set's own h column.
template <int Dim, typename Scalar>
Evaluation<Dim, Scalar> evaluate(const Scheme<Dim, Scalar>& scheme, const ParticleSet<Dim, Scalar>& particles,
                                 const NeighborLists& neighbors, const Kernel& kernel,
                                 const std::type_identity_t<Smoothing<Scalar>>& smoothing, const EvaluationRequest& request,
                                 std::type_identity_t<Scalar> cond_max);

/// Same, with the neighbour search done here.
template <int Dim, typename Scalar>
Evaluation<Dim, Scalar> evaluate(const Scheme<Dim, Scalar>& scheme, const ParticleSet<Dim, Scalar>& particles,
                                 const Kernel& kernel, const std::type_identity_t<Smoothing<Scalar>>& smoothing,
                                 const EvaluationRequest& request, std::type_identity_t<Scalar> cond_max);

}  // namespace mfv
