// The checks a suite asks for, one type per kind of check (docs/suites.md, "Checks"). A check
// names the cases, schemes and kernels it applies to by glob patterns (CheckScope); what else it
// needs depends on its kind. The runner dispatches on the type (std::visit), never on a string.
#pragma once

#include "mfv/schemes/operator.hpp"
#include "mfv/verify/cases/case_spec.hpp"

#include <map>
#include <string>
#include <variant>
#include <vector>

namespace mfv::verify {

/// What every check has: where it was defined and the globs selecting its cases, schemes and
/// kernels (a kernels check's globs select the kernels it checks).
struct CheckScope {
  long line = 0;
  std::vector<std::string> cases{"*"}, schemes{"*"}, kernels{"*"};
};

/// Polynomial reproduction of every claimed degree, per particle class and side (test fields
/// m_b(x - centre) restricted to one side), for each operator: the derivatives are the scheme's
/// outputs; the others' columns (lap, div, curl) are judged on the vector monomials m_b e_c.
struct ReproductionCheck : CheckScope {
  static constexpr const char* type = "reproduction";
  std::vector<Operator> operators{Operator::derivatives};
};

/// The moment conditions of the effective weights, probed through evaluate() at `sample`
/// particles per class and case.
struct MomentsCheck : CheckScope {
  static constexpr const char* type = "moments";
  int sample = 4;
};

/// Values at `sample` particles per class (and the listed rows) against a stored reference file.
struct ReferenceCheck : CheckScope {
  static constexpr const char* type = "reference";
  int sample = 4;
  std::vector<long> particles;  ///< particles always included (0-based rows)
  std::string file;             ///< the reference file (resolved)
  FieldSpec field;
  /// What is stored: the scheme's values (false), or its continuous form by quadrature at the same
  /// particles (true: the support integrals over the case's cell box, split by the interface).
  bool continuous = false;
};

/// The values printed in a paper (a published-values CSV), recomputed at the printed precision.
struct PublishedCheck : CheckScope {
  static constexpr const char* type = "published";
  std::string file;  ///< resolved
};

/// A deliberately broken scheme that the reproduction check must catch.
struct CanaryCheck : CheckScope {
  static constexpr const char* type = "canary";
  std::string canary;
};

/// Kernel normalisations and moments by quadrature, for the kernels matching `kernels`.
struct KernelsCheck : CheckScope {
  static constexpr const char* type = "kernels";
};

/// The smoothing / discretisation split of the error at `sample` particles per class.
struct DecompositionCheck : CheckScope {
  static constexpr const char* type = "decomposition";
  int sample = 4;
  FieldSpec field;
};

/// A refinement study per (case, kernel, scheme): observed orders against the expected ones.
struct ConvergenceCheck : CheckScope {
  static constexpr const char* type = "convergence";
  std::vector<Operator> operators{Operator::derivatives};  ///< one study per operator
  FieldSpec field;                                         ///< the scalar operators' field
  std::vector<FieldSpec> components;                       ///< the divergence's and curl's, per axis
  int levels = 4;          ///< refinement levels (dx halves each time)
  bool fixed_h = false;    ///< dx -> 0 at fixed h instead of dx/h fixed
  bool decompose = false;  ///< report: smoothing and discretisation errors at fixed h, plotted
  double band = 0.3;       ///< |observed - expected order| allowed
  std::vector<std::string> two_sided{"interior-uniform", "interior-perturbed"};  ///< classes judged two-sided
  std::map<std::string, double> expected;  ///< per output: expected order (default claim + 1 - |a|)
};

/// The double paths of the built-ins (generic and batch engine) against long double, at
/// `sample` particles per class (mfv/verify/checks/precision.hpp).
struct PrecisionCheck : CheckScope {
  static constexpr const char* type = "precision";
  int sample = 4;
};

/// The neighbour searches against the brute-force twin, per (case, kernel), in long double and
/// double (mfv/verify/checks/neighbors.hpp).
struct NeighborsCheck : CheckScope {
  static constexpr const char* type = "neighbors";
};

/// Layouts of known condition number on either side of each threshold, and the status each
/// path must report (mfv/verify/checks/conditioning.hpp). No cases, schemes or kernels.
struct ConditioningCheck : CheckScope {
  static constexpr const char* type = "conditioning";
};

/// Every particle's side against an exact predicate independent of the geometry module, per case
/// (mfv/verify/checks/sides.hpp); at least `ties` particles must lie exactly on the interface.
struct SidesCheck : CheckScope {
  static constexpr const char* type = "sides";
  long ties = 0;
};

/// Conservation of the gradient, sum_i V_i G(f)_i = 0 for every field, from the effective weights:
/// every column sum sum_i V_i phi^a_ik vanishes to round-off (mfv/verify/checks/conservation.hpp).
/// A failure only where the scheme claims it; otherwise reported as a property.
struct ConservationCheck : CheckScope {
  static constexpr const char* type = "conservation";
};

/// Summation by parts between a scheme's gradient and a divergence: sum_i V_i u_i . G(f)_i +
/// sum_i V_i f_i D(u)_i = 0 for all f, u, i.e. V_i phi^a_ik + V_k psi^a_ki = 0 for every pair.
/// `divergence`: the scheme whose divergence pairs with the gradient (default: the one the
/// scheme claims, else the scheme itself). A failure only where the pair is claimed.
struct AdjointCheck : CheckScope {
  static constexpr const char* type = "adjoint";
  std::string divergence;
};

using CheckSpec = std::variant<ReproductionCheck, MomentsCheck, ReferenceCheck, PublishedCheck, CanaryCheck, KernelsCheck,
                               DecompositionCheck, ConvergenceCheck, PrecisionCheck, NeighborsCheck, ConditioningCheck, SidesCheck,
                               ConservationCheck, AdjointCheck>;

/// The check's kind as suites spell it ("reproduction", ...).
inline const char* check_type(const CheckSpec& check) {
  return std::visit([](const auto& c) { return std::decay_t<decltype(c)>::type; }, check);
}

inline const CheckScope& check_scope(const CheckSpec& check) {
  return std::visit([](const auto& c) -> const CheckScope& { return c; }, check);
}

/// Whether a text matches a glob pattern (fnmatch, no flags), or any of several.
bool glob_matches(const std::string& pattern, const std::string& text);
bool any_glob(const std::vector<std::string>& patterns, const std::string& text);

}  // namespace mfv::verify
