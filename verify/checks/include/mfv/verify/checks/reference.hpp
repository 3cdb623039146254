// The reference check: values of a scheme on a field, at sampled particles, against the values
// stored in a reference file (written by `mfverify bless`), within each stored value's tolerance.
#pragma once

#include "mfv/core/types.hpp"
#include "mfv/schemes/scheme.hpp"
#include "mfv/verify/cases/setup.hpp"
#include "mfv/verify/checks/result.hpp"
#include "mfv/verify/references/reference_file.hpp"
#include "mfv/verify/schemes/external.hpp"
#include "mfv/verify/suite/suite.hpp"

#include <functional>
#include <map>
#include <string>
#include <vector>

namespace mfv::verify {

/// The entries of one (case, kernel, scheme): the scheme's values on the check's field at
/// `sample` particles per class and the check's listed particles, each with its status, cond
/// and round-off tolerance (docs/tolerances.md, "reference"). InputError for a listed particle
/// that does not exist.
template <int Dim>
std::vector<ReferenceEntry> reference_entries(const Setup<Dim>& s, const Scheme<Dim, Real>& scheme, const ReferenceCheck& check,
                                              const Tolerance& tol);

/// The same for a subprocess scheme: one call on the case with the check's field. Its weights are
/// not known, so the round-off scale of a value is that of the reproduction check,
/// max_j |f_j| / h^|a| over the particle's neighbours (docs/tolerances.md, "reference").
template <int Dim>
std::vector<ReferenceEntry> external_reference_entries(const Setup<Dim>& s, const Scheme<Dim, Real>& scheme, const ExternalSpec& ext,
                                                       const ReferenceCheck& check, const Tolerance& tol);

/// The computed entries of one reference file against the stored ones: one result per
/// (case, kernel, scheme) unit ("reference/<case>/<kernel>/<scheme>"). A missing stored entry is
/// an error, a different status or a value outside its tolerance a failure; a stored entry of a
/// unit that ran (unit_selected) but that was not computed is a failure (a lost output). An
/// unreadable file gives one error result naming it.
std::vector<CheckResult> compare_references(const std::string& file, const std::vector<ReferenceEntry>& computed,
                                            const std::function<bool(const std::string&)>& unit_selected,
                                            const std::map<std::string, int>& dimension_of_case);

}  // namespace mfv::verify
