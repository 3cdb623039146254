// Verification suites (TOML): cases, schemes with their claims, checks, tolerance policy.
// The format is documented in docs/suites.md.
#pragma once

#include "mfv/verify/classes.hpp"

#include <cstdint>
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
  Tolerance reproduction, moments, reference, same_as;
};

/// Reads a tolerance policy file (reference/tolerances.toml); InputError on any defect.
TolerancePolicy load_tolerances(const std::string& path);

/// An interface (docs/suites.md, "Interfaces"): a half-space n.x >= offset, a sphere, a simple
/// polygon, an open crack polyline or a closed triangle mesh. Regions are closed: inside or on
/// the boundary is side 1, outside side 0.
struct InterfaceSpec {
  std::string type;  ///< halfspace, sphere, polygon, crack, mesh
  std::vector<long double> normal;
  long double offset = 0;
  std::vector<long double> center;
  long double radius = 0;
  std::vector<std::vector<long double>> points;  ///< polygon vertices or crack points
  std::string file;                              ///< mesh (OFF/STL) or polygon vertices (CSV), resolved
  std::optional<bool> visibility;                ///< remove neighbours the interface blocks
  std::string source;                            ///< where it was defined, for messages
  /// The dimension the interface lives in (0: any, for half-spaces and spheres: their vectors').
  int dimension() const;
};

/// Reads an interface file (TOML, the keys of InterfaceSpec); InputError naming file, line, key.
InterfaceSpec load_interface_file(const std::string& path);

/// A field for reference values: one polynomial everywhere, one per side, or a seed function.
struct FieldSpec {
  std::string everywhere;              ///< polynomial text (fields::Polynomial::parse)
  std::map<int, std::string> by_side;  ///< side -> polynomial text
  std::string seed_function;           ///< e.g. "eq30"
  std::string describe() const;
};

struct CaseSpec {
  std::string name;
  long line = 0;
  int dimension = 0;
  std::string generator;  ///< lattice, seed-fig2, seed-fig4, seed-fig5, seed-fig6, seed-fig8; empty: file
  std::string file;       ///< particle CSV (resolved against the suite's directory)
  std::vector<int> count;
  long double dx = 0;
  long double perturbation = 0;  ///< amplitude in units of dx
  std::uint64_t seed = 1;
  long double m = 0, n = 0;      ///< seed-fig2 / seed-fig6 moves
  std::optional<InterfaceSpec> interface;
  bool on_interface = false;     ///< add particles exactly on the interface (vertices, tips, edges)
  long double grading = 1;       ///< lattice: each spacing is `grading` times the previous one
  std::vector<std::string> kernels;
  enum class HRule { absolute, over_dx, support_over_dx } h_rule = HRule::absolute;
  long double h_value = 0;
  std::vector<ParticleClass> classes;  ///< classes to check (default: all)

  /// h for a kernel of the given support (kappa): h, h_over_dx * dx or support_over_dx * dx / kappa.
  long double h_for(int support) const;
};

/// A scheme under test. Claims default to the scheme's own (Scheme::claimed_degree).
struct SchemeSpec {
  std::string name;
  long line = 0;
  std::map<std::string, int> claims;  ///< derivative name ("value", "d_x", ...) -> degree
  std::optional<bool> piecewise;      ///< claims hold for a different polynomial on each side
  /// Added to the suite from a plugin (--plugin) rather than named by it: only the checks that
  /// derive their expectations from the claims (reproduction, moments) run it.
  bool added = false;
};

struct CheckSpec {
  std::string type;  ///< reproduction, moments, reference, published, canary, kernels, decomposition, convergence
  long line = 0;
  std::vector<std::string> cases{"*"}, schemes{"*"};  ///< glob patterns
  int sample = 4;            ///< moments / reference: particles per class and case
  std::vector<long> particles;  ///< reference: particles always included (0-based rows)
  std::string file;          ///< reference / published: data file (resolved)
  std::optional<FieldSpec> field;  ///< reference: the field
  std::string canary;        ///< canary: the broken scheme
  std::vector<std::string> kernels{"*"};  ///< globs on the case's kernels the check runs with
  // convergence
  int levels = 4;                          ///< refinement levels (dx halves each time)
  bool fixed_h = false;                    ///< dx -> 0 at fixed h instead of dx/h fixed
  bool decompose = false;                  ///< report: smoothing and discretisation errors at fixed h, plotted
  double band = 0.3;                       ///< |observed - expected order| allowed
  std::vector<std::string> two_sided{"interior-uniform", "interior-perturbed"};  ///< classes judged two-sided
  std::map<std::string, double> expected;  ///< per output: expected order (default claim + 1 - |a|)
};

struct Suite {
  std::string name, description;
  std::string path;  ///< suite file
  std::vector<CaseSpec> cases;
  std::vector<SchemeSpec> schemes;
  std::vector<CheckSpec> checks;
  TolerancePolicy tolerances;
};

/// The suite's checks applied to the given (plugin) schemes: they are added to the suite's
/// schemes (marked `added`); unless keep_builtins, the suite's own schemes and its canaries are
/// dropped so that the run is about the given schemes.
void adopt_schemes(Suite& suite, const std::vector<std::string>& names, bool keep_builtins);

/// Reads and validates a suite. Every defect is an InputError "FILE:LINE: WHERE: key 'K': WHAT"
/// (unknown keys included, with the keys that are allowed).
Suite load_suite(const std::string& path);

}  // namespace mfv::verify
