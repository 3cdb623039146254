// Refinement studies: error norms per particle class and derivative over a sequence of lattices,
// observed orders (pairwise and least squares over the asymptotic range), the expected order of
// the scheme's claim, a two-sided band, and the Grid Convergence Index of Celik et al. (2008).
//
// Norms over the particles P of a class, e_j = estimate - exact at particle j:
//   Linf = max_P |e_j|,   L1 = sum_P V_j |e_j| / sum_P V_j,   L2 = sqrt(sum_P V_j e_j^2 / sum_P V_j)
// (volume-weighted means, so that they compare across levels with different particle counts).
#pragma once

#include "mfv/verify/cases/case_spec.hpp"
#include "mfv/verify/cases/classes.hpp"
#include "mfv/schemes/operator.hpp"
#include "mfv/verify/ranks/ranks.hpp"

#include <cstdint>
#include <functional>
#include <map>
#include <string>
#include <vector>

namespace mfv::verify {

/// A study: the lattice of `base` (a lattice case: dimension, count, dx, perturbation fraction,
/// seed, interface, h rule) refined `levels` times, halving dx (count - 1 doubles) each time.
/// With fixed_h the smoothing length stays that of level 0 (dx -> 0 at fixed h); otherwise h
/// follows dx (dx/h fixed), the setting in which a k-th order scheme converges like h^(k+1-|a|).
/// A periodic base case (CaseSpec::periodic) keeps its box: level l has count 2^l particles along
/// a periodic axis, the neighbour search wraps and the field must be periodic on the box.
/// `op` selects the operator (mfv/schemes/operator.hpp): its columns are the study's outputs,
/// `components` its vector field for the divergence and curl (one FieldSpec per component).
struct StudySpec {
  CaseSpec base;
  std::string scheme, kernel;
  Operator op = Operator::derivatives;
  FieldSpec field;
  std::vector<FieldSpec> components;
  int levels = 4;
  bool fixed_h = false;
  bool decompose = false;  ///< reports: also the smoothing / discretisation split at fixed h
  double band = 0.3;                       ///< |observed - expected| allowed
  /// Classes judged two-sided (|observed - expected| <= band); the others one-sided (observed >=
  /// expected - band). Outside the interior the L2 norm of a class mixes sub-populations whose
  /// share of the class changes with h (particles near where the interface meets the boundary,
  /// the handful of boundary particles of a 1D case), so faster than claimed is not a fault there.
  std::vector<std::string> two_sided{"interior-uniform", "interior-perturbed"};
  std::map<std::string, double> expected;  ///< per output name: overrides claim + 1 - |a|
};

struct Norms {
  double linf = 0, l1 = 0, l2 = 0;
  double floor = 0;  ///< round-off floor of Linf: max over particles of 64 cond eps F / h^|a|
  std::size_t particles = 0, not_evaluated = 0;
};

struct StudyLevel {
  double dx = 0, h = 0;
  std::size_t n_particles = 0;
  /// The bytes the level's per-particle arrays take, over its own particles on every rank
  /// (positions, volumes, sides, h, fields, neighbour lists, values, diagnostics, classes):
  /// counted, so the same for any number of ranks; halos and periodic images not included.
  std::uint64_t bytes = 0;
  double seconds = 0;
  /// norms[class][output]
  std::map<ParticleClass, std::vector<Norms>> norms;
};

/// Orders are fitted to the L2 norm (a volume-weighted RMS: stable under the random worst case
/// that makes Linf jump from one perturbed lattice to the next); the Linf slope is reported too.
struct OrderFit {
  std::vector<double> pairwise;  ///< between consecutive levels (L2); NaN where not computable
  double least_squares = 0;      ///< slope of log L2 vs log h over the used levels
  double least_squares_linf = 0; ///< the same fit to Linf, for information
  int first_level = 0, n_used = 0;
  double expected = 0;
  bool two_sided = true;  ///< judged |observed - expected| <= band, else observed >= expected - band
  bool within_band = false;
  /// Outside the band with pairwise orders that have not settled (refine_verdict): no verdict;
  /// `why` gives the evidence and the levels it would take.
  bool inconclusive = false;
  std::string why;  ///< levels left out and why
};

/// The verdict of an order outside its band, where the refinement may not have reached its
/// asymptotic range. The settled range is the finest levels over which each pairwise order (L2,
/// between consecutive usable levels) is within tol of the next finer one (tol = band / 2, the
/// asymptotic-range test: Celik's ratio of successive GCIs is r^(p_fine - p_coarse), 1 within a
/// factor r^tol). Three or more levels settled: the fit over them decides (within the band, or
/// FAIL). Fewer with three or more usable levels: inconclusive where the refinement is arriving
/// (the finest pairwise order within the band, or the changes of the pairwise order shrinking by
/// a steady ratio q < 1 towards a limit within it), with the last pairwise orders and, where they
/// shrink, how many more levels it would take for a change to fall below tol; FAIL otherwise.
/// Two usable levels: the verdict stands (nothing to test).
void refine_verdict(OrderFit& fit, const std::vector<double>& h, const std::vector<double>& e, const std::vector<double>& floor, double band,
                    std::size_t finest_particles, int dimension);

struct StudyResult {
  StudySpec spec;
  int dimension = 0;
  std::vector<std::string> outputs;  ///< derivative or operator column names
  std::vector<int> output_degree;    ///< |a| (lap: 2, div and curl: 1)
  std::vector<StudyLevel> levels;
  std::map<ParticleClass, std::vector<OrderFit>> orders;
};

/// The study's scheme and, for another operator than the derivatives, the operator ("rsph2",
/// "rsph2 laplacian"): its name in titles and messages.
std::string study_label(const StudySpec& spec);

/// Progress of a study: (level, levels, fraction of this level done).
using Progress = std::function<void(int, int, double)>;

/// A progress bar on standard error: redrawn in place on a terminal ("level 2/5 [#####-----] 50%"),
/// one line per finished level otherwise.
Progress progress_bar();

/// Runs a study (long double, all particles of every level). Throws InputError for a base that is
/// not a lattice or a field of the wrong dimension. Collective over `ranks`: each level's lattice
/// decomposed along its last axis (a halo of one support radius), each rank evaluating its own
/// planes; every rank returns the same result, the same bits for any number of ranks.
StudyResult run_study(const StudySpec& spec, const Progress& progress = {}, const Ranks& ranks = serial_ranks());

/// Why the levels of a study on this lattice case of dimension dim cannot be decomposed over
/// more than one rank (wall particles, particles on its interface, a shuffled lattice, periodic
/// along its last axis), or empty when they can.
std::string why_not_decomposed(const CaseSpec& c, int dim);

/// Least-squares slope of log e against log h over the levels with e above 100x their floor (the
/// asymptotic range); pairwise orders too. fixed_h studies fit against dx.
OrderFit fit_orders(const std::vector<double>& h, const std::vector<double>& e, const std::vector<double>& floor);

/// Grid Convergence Index, Celik et al. (2008), for three grids h1 < h2 < h3 (fine to coarse)
/// and their solutions phi1, phi2, phi3: apparent order p (fixed-point iteration), extrapolated
/// value phi_ext^21, approximate and extrapolated relative errors, and GCI_fine^21 with Fs = 1.25.
struct Gci {
  double r21 = 0, r32 = 0, p = 0, phi_ext = 0, e_a = 0, e_ext = 0, gci_fine = 0;
  bool converged = false;  ///< the fixed-point iteration for p converged
  bool oscillatory = false;  ///< the changes between grids alternate in sign (s < 0)
};
Gci grid_convergence_index(double h1, double h2, double h3, double phi1, double phi2, double phi3);

/// A Markdown table of the study: norms per level, orders per class and output; with_time adds
/// each level's wall time (left out of committed reports, which must reproduce byte for byte).
std::string study_markdown(const StudyResult& r, bool with_time = true);

}  // namespace mfv::verify
