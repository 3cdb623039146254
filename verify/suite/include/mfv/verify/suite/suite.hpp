// Verification suites (TOML): cases, schemes with their claims, checks, tolerance policy.
// The format is documented in docs/suites.md.
#pragma once

#include "mfv/verify/cases/case_spec.hpp"
#include "mfv/verify/suite/check_spec.hpp"

#include <map>
#include <optional>
#include <string>
#include <vector>

namespace mfv::verify {

/// Tolerance of one quantity: tol = cond * eps * (relative * |exact| + absolute * scale), where
/// scale is the magnitude the quantity is computed from (documented per check in
/// docs/tolerances.md), cond the particle's condition number and eps that of the scalar.
struct Tolerance {
  double relative = 64;
  double absolute = 64;
  std::string rationale;
  std::string measured;
};

struct TolerancePolicy {
  std::string source;  ///< file it was read from (resolved path)
  std::string name;    ///< as the suite names it (relative), for provenance
  Tolerance reproduction, moments, reference, same_as, precision, conditioning, conservation;
};

/// Reads a tolerance policy file (reference/tolerances.toml); InputError on any defect.
TolerancePolicy load_tolerances(const std::string& path);

/// Reads an interface file (TOML, the keys of InterfaceSpec); InputError naming file, line, key.
InterfaceSpec load_interface_file(const std::string& path);

/// A scheme under test. Claims default to the scheme's own (Scheme::claimed_degree).
struct SchemeSpec {
  std::string name;
  long line = 0;
  std::map<std::string, int> claims;  ///< derivative name ("value", "d_x", ...) -> degree
  std::optional<bool> piecewise;      ///< claims hold for a different polynomial on each side
  std::optional<bool> conservative;   ///< claims sum_i V_i G(f)_i = 0 (Scheme::conservative)
  std::optional<std::string> adjoint; ///< claims its gradient is minus the adjoint of this scheme's divergence (empty: none)
  /// Added to the suite from a plugin (--plugin) rather than named by it: only the checks that
  /// derive their expectations from the claims (reproduction, moments) run it.
  bool added = false;
};

struct Suite {
  std::string name, description;
  std::string path;  ///< suite file
  std::vector<CaseSpec> cases;
  std::vector<SchemeSpec> schemes;
  std::vector<CheckSpec> checks;
  TolerancePolicy tolerances;
};

/// The suite's scheme of that name, or nullptr.
const SchemeSpec* find_scheme_spec(const Suite& suite, const std::string& name);

/// The suite's checks applied to the given (user's) schemes. A suite that names one of them in a
/// [[scheme]] is the user's own and keeps its schemes and checks; the others are added (marked
/// `added`). A suite that names none of them (the default suite) gets them all added and, unless
/// keep_builtins, loses its own schemes and canaries, so that the run is about the given schemes.
void adopt_schemes(Suite& suite, const std::vector<std::string>& names, bool keep_builtins);

/// Reads and validates a suite. Every defect is an InputError "FILE:LINE: WHERE: key 'K': WHAT"
/// (unknown keys included, with the keys that are allowed).
Suite load_suite(const std::string& path);

}  // namespace mfv::verify
