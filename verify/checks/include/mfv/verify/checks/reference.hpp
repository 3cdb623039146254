// The reference check: values of a scheme on a field, at sampled particles, against the values
// stored in a reference file (written by `mfverify bless`), within each stored value's tolerance.
#pragma once

#include "mfv/core/types.hpp"
#include "mfv/geometry/interface.hpp"
#include "mfv/quadrature/integrate.hpp"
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

/// The quadrature's requested accuracy for stored continuous forms (that of the decomposition check).
inline constexpr quadrature::Tolerance kContinuousReferenceQuadrature{1e-11, 1e-12};

/// The entries of a continuous-form reference check (form = "continuous"): the continuous form of
/// the scheme (the built-in it is or claims to equal) by quadrature over the case's cell box, split
/// by the interface, at the same particles as reference_entries; unit
/// "reference-continuous/<case>/<kernel>/<scheme>". A value's tolerance is twice its estimated
/// quadrature error plus its solve's round-off (docs/tolerances.md, "reference"), tol gives the
/// round-off allowed on cond; a singular or ill-conditioned continuous system is stored as such,
/// and a failed quadrature is an error (std::runtime_error naming the particle). Per-particle h:
/// h_i at the particle and, outside gather mode, the case's field for h(y) (case_smoothing_field;
/// InputError for a case without one).
template <int Dim>
std::vector<ReferenceEntry> continuous_reference_entries(const Setup<Dim>& s, const Scheme<Dim, Real>& scheme,
                                                         const geometry::Interface<Dim>* interface, const ReferenceCheck& check,
                                                         const Tolerance& tol);

/// The computed entries of one reference file against the stored ones: one result per
/// (case, kernel, scheme) unit ("reference/<case>/<kernel>/<scheme>"). A missing stored entry is
/// an error; a different status, a value outside its tolerance, a condition number outside its
/// stored precision (6 significant digits) and round-off, or a value that does not read back from
/// its own formatting (format_roundtrip, as bless writes it) a failure; a stored entry of a
/// unit that ran (unit_selected) but that was not computed is a failure (a lost output). An
/// unreadable file gives one error result naming it.
std::vector<CheckResult> compare_references(const std::string& file, const std::vector<ReferenceEntry>& computed,
                                            const std::function<bool(const std::string&)>& unit_selected,
                                            const std::map<std::string, int>& dimension_of_case);

}  // namespace mfv::verify
