// Error decomposition (Quinlan, Basa & Lastiwka 2006): at a particle, the total error of a
// scheme, discrete - exact, is the smoothing error of the kernel approximation, continuous -
// exact, plus the discretisation error of the particle sum, discrete - continuous. The continuous
// form is the scheme with sums replaced by integrals over the support within the domain box
// (mfv/quadrature/continuous.hpp).
#pragma once

#include "mfv/core/types.hpp"
#include "mfv/geometry/interface.hpp"
#include "mfv/particles/particle_set.hpp"
#include "mfv/quadrature/continuous.hpp"
#include "mfv/quadrature/integrate.hpp"
#include "mfv/schemes/operator.hpp"
#include "mfv/verify/cases/classes.hpp"
#include "mfv/verify/cases/case_spec.hpp"

#include <optional>
#include <string>
#include <vector>

namespace mfv::verify {

/// One (particle, output) of a decomposition.
struct DecompositionRow {
  Index particle = 0;
  ParticleClass particle_class = ParticleClass::interior_perturbed;
  std::string output;
  Real exact = 0, discrete = 0;
  double continuous = 0;
  double smoothing = 0, discretisation = 0, total = 0;  ///< continuous - exact, discrete - continuous, discrete - exact
  double quadrature_error = 0;                          ///< estimated error of the continuous value
  /// 1-norm condition numbers of the particle's discrete system and of the continuous form's
  /// (scaled) system; inf when singular. Either above 1/sqrt(eps) of its scalar fails the row.
  double discrete_cond = 1, continuous_cond = 1;
  std::string status;                                   ///< discrete status, or the quadrature's failure
  std::size_t quadrature_fallbacks = 0;                 ///< angular integrals that needed GSL's CQUAD
  std::size_t quadrature_rounding = 0;                  ///< integrals accepted at the rounding floor
};

/// The scheme whose continuous form splits a scheme's error: itself for a built-in, the built-in
/// a user's scheme claims to equal (same_as) otherwise; InputError when it claims none.
std::string continuous_form_of(const std::string& scheme);

/// A field given by its text(s) (FieldSpec) as the quadrature reads it: value and gradient by side.
template <int Dim>
quadrature::Field<Dim> continuous_field(const FieldSpec& field);

/// The continuous form of a built-in scheme at x, a particle on side `side`, and why it could not
/// be evaluated (empty when it was): a quadrature failure, a singular continuous system, one above
/// 1/sqrt(eps) of double, or a point outside the domain box.
template <int Dim>
struct ContinuousAt {
  quadrature::ContinuousResult<Dim> result;
  std::string failure;
};

/// Evaluates it (quadrature::continuous_evaluate) with a smoothing field: h_of_x the particle's
/// own h_i, SmoothingField::uniform(h) for one h.
template <int Dim>
ContinuousAt<Dim> continuous_at(const std::string& builtin, const Kernel& kernel, const quadrature::SmoothingField<Dim>& smoothing,
                                double h_of_x, const quadrature::Domain<Dim>& domain, const Vec<Dim, double>& x,
                                const quadrature::Field<Dim>& field, const quadrature::Tolerance& tol, int side);

/// h as a field of position given by an expression (fields::Polynomial::parse: a polynomial,
/// with sin/cos/exp factors), in `mode`; its bound over a box from |coefficients| and the box's
/// largest |coordinates| (sin and cos at most 1, exp at its largest). InputError naming `where`
/// when the text does not parse.
template <int Dim>
quadrature::SmoothingField<Dim> expression_smoothing_field(const std::string& text, HMode mode, const std::string& where);

/// A lattice case's per-particle h (CaseSpec::h_per_particle) as a field of position in `mode`,
/// the continuous limit of its h_j = (h / dx) V_j^(1/d). Graded: the cell width along axis a
/// grows linearly with the coordinate, w_a(y) = dx + (grading - 1) y_a, which is dx grading^k at
/// the k-th particle (constant beyond the last but one, as the generator makes the last cell),
/// and h(y) = (h / dx) (prod_a w_a(y_a))^(1/d). Stepped: h / dx times dx below the plane between
/// the two halves and step dx above it (a break). std::nullopt for any other case (a file's
/// particles, the other generators): their h is known at the particles only.
template <int Dim>
std::optional<quadrature::SmoothingField<Dim>> case_smoothing_field(const CaseSpec& spec, Real h, HMode mode);

/// Decomposes the error of a scheme at the target particles (all if empty): the discrete values
/// are the scheme's own (any kind: mfv/verify/schemes/evaluate.hpp), the continuous form that of
/// continuous_form_of(scheme). The field is
/// given by its polynomial text(s) (FieldSpec: one polynomial, or one per side); the particles'
/// field values are sampled from it. The domain box is [lo, hi]; sides come from the interface when
/// given, else from the particles. With per-particle h (smoothing.per_particle: the particles' h
/// column) the continuous form at particle i takes h_i for h(x) and, outside gather mode,
/// h_field for h(y) (InputError without it).
template <int Dim>
std::vector<DecompositionRow> decompose(const ParticleSet<Dim, Real>& particles, const std::string& scheme,
                                        const std::string& kernel, const Smoothing<Real>& smoothing, const Vec<Dim, double>& lo,
                                        const Vec<Dim, double>& hi, const geometry::Interface<Dim>* interface,
                                        const FieldSpec& field, const std::vector<Index>& targets, const quadrature::Tolerance& tol,
                                        const quadrature::SmoothingField<Dim>* h_field = nullptr);

/// The decomposition of an operator's columns (mfv/schemes/operator.hpp) from that of each
/// component field (per_component[c]: decompose() of component c, the same particles and
/// outputs in the same order): per particle and column sum_t coefficient_t row_t of exact,
/// discrete and continuous values, the errors recomputed from those sums, the quadrature error
/// sum_t |coefficient_t| error_t, the worst condition numbers, fallbacks and rounding summed,
/// the first status that is not ok. std::invalid_argument when the rows do not match.
std::vector<DecompositionRow> combine_decomposition(const std::vector<OperatorColumn>& columns,
                                                    const std::vector<std::string>& outputs,
                                                    const std::vector<std::vector<DecompositionRow>>& per_component);

/// The cell box of a particle set: its bounding box widened by half the typical spacing
/// (mean volume ^ (1/d)) on every side, the domain the particles discretise.
template <int Dim>
std::pair<Vec<Dim, double>, Vec<Dim, double>> cell_box(const ParticleSet<Dim, Real>& particles);

/// Convergence of the discrete operator to its continuous limit at fixed h as dx -> 0: lattices of
/// spacing h / ratio, h / (2 ratio), ... (levels of them) filling [0, length]^d, evaluated at a
/// particle in the interior and one at the free boundary x = 0 (both lattice points at every
/// level). Per level: dx, max |discrete - continuous| over the outputs at each point; fitted
/// orders by least squares on log error vs log dx.
struct ConvergenceLevel {
  double dx = 0;
  double interior = 0, boundary = 0;  ///< max over outputs of |discrete - continuous|
  /// Per output (ConvergenceStudy::outputs): |continuous - exact| and |discrete - continuous|.
  std::vector<double> smoothing_interior, discretisation_interior, smoothing_boundary, discretisation_boundary;
};
struct ConvergenceStudy {
  std::vector<std::string> outputs;
  std::vector<ConvergenceLevel> levels;
  double interior_order = 0, boundary_order = 0;
  std::string report;  ///< a printable table
};
template <int Dim>
ConvergenceStudy discretisation_convergence(const std::string& scheme, const std::string& kernel, double h, double length,
                                            double ratio, int levels, const FieldSpec& field, const quadrature::Tolerance& tol);

/// Least-squares slope of log(e) against log(dx) over the levels with e above the floor.
double fitted_order(const std::vector<double>& dx, const std::vector<double>& e, double floor);

}  // namespace mfv::verify
