// The convergence check: a refinement study (mfv/verify/studies/convergence.hpp) per
// (case, kernel, scheme) the check selects, judged per (class, output) by its observed order
// against the expected one.
#pragma once

#include "mfv/verify/checks/result.hpp"
#include "mfv/verify/studies/convergence.hpp"
#include "mfv/verify/suite/suite.hpp"

#include <string>
#include <vector>

namespace mfv::verify {

/// One study on a perturbed lattice, as `mfverify converge` and the Python module's converge()
/// set it (their options, docs/cli.md): level 0 a lattice of `count` particles per axis and
/// spacing dx (default 1 / (count - 1), 1 / count along a periodic axis), the field (or
/// `component`s for divergence and curl, or `side_field`s "S=EXPR" with split_x).
struct ConvergeSpec {
  int dim = 0, count = 17, levels = 5;
  std::string scheme, kernel, field, split_x, dx, periodic, op = "derivatives", h_mode;
  std::vector<std::string> side_field, component;
  double perturb = 0.2, support_over_dx = 3.2, band = 0.3, grading = 1;
  unsigned long long seed = 17;
  bool fixed_h = false;
};

/// The suite of that one study: one lattice case, the scheme, one convergence check. InputError
/// naming the option for a value out of range or a field that does not fit the operator.
Suite converge_suite(const ConvergeSpec& o);

/// The studies of a suite's convergence checks: one per (case, kernel, scheme) they select,
/// leaving out schemes that lack the case's dimension or need a smoother kernel (added to
/// not_applicable as skipped results, when given). InputError for a selected case that is not a
/// lattice.
std::vector<StudySpec> convergence_studies(const Suite& suite, std::vector<CheckResult>* not_applicable = nullptr);

/// One check per (case, kernel, scheme, class, output) of a study: pass when the least-squares
/// order is within the band of the expected order.
std::vector<CheckResult> convergence_checks(const StudyResult& r);

}  // namespace mfv::verify
