// The reproduction check: the scheme applied to every test monomial m_b(x - centre) restricted
// to one side, |b| <= claim + 1 (at most 4), against the exact derivatives of that field, at
// every particle; one result per (class, output): the achieved degree against the claim. Exact
// means within the round-off tolerance (docs/tolerances.md, "reproduction").
//
// With an operator's columns (mfv/schemes/operator.hpp), each column sum_t c_t D_{o_t} u_{c_t} is
// applied to the vector monomials m_b e_c of every component c it reads (for the divergence
// D_c m_b, for the 2D curl D_x m_b on e_2 and -D_y m_b on e_1) and judged against the same column
// of the exact derivatives; the claims are then per column, one result per (class, column), and
// a column reproduces degree p when it does for every component. The tolerance of a combination
// scales with sum_t |c_t|.
#pragma once

#include "mfv/core/types.hpp"
#include "mfv/schemes/operator.hpp"
#include "mfv/schemes/scheme.hpp"
#include "mfv/verify/cases/setup.hpp"
#include "mfv/verify/checks/claims.hpp"
#include "mfv/verify/checks/result.hpp"
#include "mfv/verify/schemes/external.hpp"
#include "mfv/verify/suite/suite.hpp"

#include <array>
#include <string>
#include <vector>

namespace mfv::verify {

/// A reproduction check per particle, for maps of failing checks (`mfverify run --vtk DIR`): each
/// particle's position and class, and per judged output (or operator column) the achieved degree
/// (the check's highest tested degree when none failed, -1 when constants fail, -2 for a particle
/// not evaluated) and the worst error / tolerance over the claimed degrees.
struct ParticleMap {
  std::string id;  ///< the check's unit: reproduction/<case>/<kernel>/<scheme>[/<pass>]
  int dimension = 0;
  std::vector<std::array<long double, 3>> positions;
  std::vector<int> particle_class;  ///< ParticleClass as its index
  std::vector<std::string> outputs;
  std::vector<std::vector<int>> achieved;   ///< [output][particle]
  std::vector<std::vector<double>> ratio;   ///< [output][particle]
};

/// From the scheme's effective weights (built-in, canary and plugin schemes): one weight
/// computation per particle serves every test field.
template <int Dim>
std::vector<CheckResult> reproduction_check(const Setup<Dim>& s, const Scheme<Dim, Real>& scheme, const Claims<Dim>& claims,
                                            const Tolerance& tol, const std::vector<OperatorColumn>* columns = nullptr,
                                            ParticleMap* map = nullptr);

/// For an external scheme: one subprocess call per test field (monomial and side), the calls run
/// concurrently. InputError for a call that fails (the first in call order).
template <int Dim>
std::vector<CheckResult> external_reproduction_check(const Setup<Dim>& s, const Scheme<Dim, Real>& scheme, const ExternalSpec& ext,
                                                     const Claims<Dim>& claims, const Tolerance& tol,
                                                     const std::vector<OperatorColumn>* columns = nullptr, ParticleMap* map = nullptr);

}  // namespace mfv::verify
