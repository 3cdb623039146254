// Conservation properties of a scheme's gradient, from its effective weights phi^a_ik (the weight
// of particle k in G_a at particle i; docs/mathematics.md, "Conservation"):
//   conservation  sum_i V_i G(f)_i = 0 for every field f  <=>  sum_i V_i phi^a_ik = 0 for every k
//   adjoint       sum_i V_i u_i . G(f)_i + sum_i V_i f_i D(u)_i = 0 for all f, u, with D(u) =
//                 sum_a D_a u_a the divergence of a second scheme (weights psi^a)
//                 <=>  V_i phi^a_ik + V_k psi^a_ki = 0 for every pair (i, k) and axis a
// Both are judged against round-off (the policy's `conservation`, eps * absolute * scale with
// the scale of the sums involved) and reported as a property: one result per (case, kernel,
// scheme), achieved 1 where it holds and 0 where not, claimed 1 or 0; a failure only where claimed.
// A prior gradient's terms (dsph) are not part of either sum.
#pragma once

#include "mfv/core/types.hpp"
#include "mfv/schemes/scheme.hpp"
#include "mfv/verify/cases/setup.hpp"
#include "mfv/verify/checks/result.hpp"
#include "mfv/verify/suite/suite.hpp"

namespace mfv::verify {

/// UnsupportedError (operator_columns') when the scheme has no gradient.
template <int Dim>
CheckResult conservation_check(const Setup<Dim>& s, const Scheme<Dim, Real>& scheme, const std::string& name, bool claimed,
                               const Tolerance& tol);

/// The gradient of `gradient` against the divergence of `divergence` (named divergence_name).
/// UnsupportedError when either has no first derivatives.
template <int Dim>
CheckResult adjoint_check(const Setup<Dim>& s, const Scheme<Dim, Real>& gradient, const std::string& name,
                          const Scheme<Dim, Real>& divergence, const std::string& divergence_name, bool claimed, const Tolerance& tol);

}  // namespace mfv::verify
