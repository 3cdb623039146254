#include "mfv/verify/studies/convergence.hpp"

#include "mfv/core/error.hpp"
#include "mfv/core/format.hpp"
#include "mfv/core/parallel.hpp"
#include "mfv/verify/cases/interfaces.hpp"
#include "mfv/particles/generators.hpp"

#include "mfv/verify/cases/setup.hpp"
#include "mfv/verify/schemes/evaluate.hpp"
#include "mfv/verify/schemes/registry.hpp"
#include "mfv/geometry/classify.hpp"
#include "mfv/particles/periodic.hpp"
#include "mfv/schemes/operator.hpp"
#include "mfv/schemes/scheme.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <numeric>
#include <cstring>
#include <cmath>
#include <cstdlib>
#include <limits>
#include <optional>
#include <span>

namespace mfv::verify {

namespace {


/// The particles of one level on this rank: the originals (the rest of the set are periodic
/// images), the rank's own among them (evaluated and judged; the others its halo), and the index
/// of each original in the whole level. One rank: all of the level, own = originals.
struct LevelPart {
  std::size_t n_originals = 0;
  std::size_t own_first = 0, own_end = 0;  ///< local indices of the own particles
  std::vector<std::size_t> global;         ///< per original (empty on one rank: the local index)
  std::size_t n_whole = 0;                 ///< originals of the whole level
  std::size_t plane_size = 1;              ///< particles per plane of the lattice normal to its last axis
  std::size_t n_planes = 1;
  std::size_t global_index(std::size_t i) const { return global.empty() ? i : global[i]; }
  /// The block of the reductions a particle's terms are summed in: its plane (one past the last
  /// for particles beyond the lattice: walls, interface particles).
  std::size_t block(std::size_t i) const { return std::min(global_index(i) / plane_size, n_planes); }
};

/// The scheme's values and diagnostics at the own particles of one level: threads over chunks of
/// particles, results in particle order (deterministic). Indexed by own particle: local index
/// minus LevelPart::own_first (a halo particle has none).
template <int Dim>
struct LevelValues {
  std::vector<Real> values;  ///< [particle * n_outputs + output]; NaN where not evaluated
  std::vector<Diagnostics<Real>> diagnostics;
};

template <int Dim>
LevelValues<Dim> evaluate_level(const Scheme<Dim, Real>& scheme, const ParticleSet<Dim, Real>& particles,
                                const NeighborLists& neighbors, const Kernel& kernel, const Smoothing<Real>& h, const LevelPart& part,
                                int level, int levels, const Progress& progress) {
  const std::size_t n_out = scheme.outputs().size(), n = part.n_originals;
  const std::size_t first = part.own_first, end = part.own_end;
  LevelValues<Dim> lv{std::vector<Real>((end - first) * n_out, std::numeric_limits<Real>::quiet_NaN()),
                      std::vector<Diagnostics<Real>>(end - first)};
  if (first == end) return lv;  // a rank without own particles (more ranks than planes)
  if (find_external(scheme.name())) {  // a subprocess scheme: one call on the whole level
    EvaluationRequest req;
    for (std::size_t i = first; i < end; ++i)
      if (!particles.is_wall(i)) req.targets.push_back(static_cast<Index>(i));
    const auto ev = evaluate_scheme<Dim>(scheme.name(), particles, neighbors, kernel, h, req, default_cond_max<Real>(),
                                         fmt::format("convergence level {}, {} particles", level, n));
    for (std::size_t t = 0; t < ev.targets.size(); ++t) {
      const std::size_t i = ev.targets[t] - first;
      lv.diagnostics[i] = ev.diagnostics[t];
      for (std::size_t o = 0; o < n_out; ++o) lv.values[i * n_out + o] = ev.value(t, o);
    }
    if (progress) progress(level, levels, 1.0);
    return lv;
  }
  const std::size_t chunk = std::max<std::size_t>(256, (end - first) / 64);
  const long n_chunks = static_cast<long>((end - first + chunk - 1) / chunk);
  std::atomic<long> done{0};
  ExceptionCollector errors;
#pragma omp parallel for schedule(dynamic, 1)
  for (long ch = 0; ch < n_chunks; ++ch) {
    errors.run(ch, [&] {
      EvaluationRequest req;
      for (std::size_t i = first + static_cast<std::size_t>(ch) * chunk; i < std::min(end, first + static_cast<std::size_t>(ch + 1) * chunk); ++i)
        if (!particles.is_wall(i)) req.targets.push_back(static_cast<Index>(i));
      if (!req.targets.empty()) {  // (a chunk of wall particles only has none)
        const auto ev = evaluate(scheme, particles, neighbors, kernel, h, req, default_cond_max<Real>());
        for (std::size_t t = 0; t < ev.targets.size(); ++t) {
          const std::size_t i = ev.targets[t] - first;
          lv.diagnostics[i] = ev.diagnostics[t];
          for (std::size_t o = 0; o < n_out; ++o) lv.values[i * n_out + o] = ev.value(t, o);
        }
      }
      const long k = ++done;
      if (progress) {
#pragma omp critical(mfv_progress)
        progress(level, levels, static_cast<double>(k) / static_cast<double>(n_chunks));
      }
    });
  }
  errors.rethrow();
  return lv;
}

/// What a study judges: the operator's columns of the scheme that computes it, and the field
/// per component.
template <int Dim>
struct StudyOperator {
  std::unique_ptr<Scheme<Dim, Real>> scheme;
  std::vector<OperatorColumn> columns;
  std::vector<PiecewisePolynomial<Dim, Real>> fields;  ///< one per component
  std::vector<int> degree;                             ///< |a| of each column
};

/// The terms of a level's norms over some particles: the largest error and floor, the sums of
/// V e, V e^2 and V, the counts.
struct NormTerms {
  Real linf = 0, l1 = 0, l2 = 0, vol = 0, floor = 0;
  std::uint64_t particles = 0, not_evaluated = 0;
};

/// One block's terms for one class and column, as ranks exchange them.
struct BlockTerms {
  std::uint64_t block = 0;
  std::int32_t cls = 0;
  std::uint32_t column = 0;
  NormTerms terms;
};

/// The error norms per class and column of one level (convergence.hpp: Linf, L1, L2 weighted by
/// volume) and their round-off floors, 64 cond eps max_j |f_j| / h^|a| over the particles (the
/// largest component), h the particle's own with per-particle h; over the own particles of every
/// rank, wall particles left out. The sums run particle by particle within a block (a plane of
/// the lattice, LevelPart::block), then block by block in order: the same additions in the same
/// order whichever rank holds a block, so the norms are the same bits for any number of ranks.
template <int Dim>
std::map<ParticleClass, std::vector<Norms>> level_norms(const ParticleSet<Dim, Real>& particles, const LevelPart& part,
                                                         const NeighborLists& neighbors, const std::vector<ParticleClass>& classes,
                                                         const StudyOperator<Dim>& op, const std::vector<std::vector<Real>>& component_values,
                                                         const LevelValues<Dim>& lv, const Smoothing<Real>& smoothing, const Ranks& ranks) {
  const Real eps = std::numeric_limits<Real>::epsilon();
  const auto outputs = op.scheme->outputs();
  const std::size_t n_col = op.columns.size();
  std::map<std::pair<std::size_t, ParticleClass>, std::vector<NormTerms>> acc;  // (block, class) -> per column
  for (std::size_t i = part.own_first; i < part.own_end; ++i) {
    if (particles.is_wall(i)) continue;
    const Real h = smoothing.per_particle ? particles.h[i] : smoothing.h;
    auto& a = acc[{part.block(i), classes[i]}];
    if (a.empty()) a.resize(n_col);
    const std::size_t own = i - part.own_first;  // the index of lv's arrays
    if (lv.diagnostics[own].status != SolveStatus::ok) {
      for (auto& x : a) ++x.not_evaluated;
      continue;
    }
    Real big = 0;
    for (const auto& f : component_values)
      for (const Index j : neighbors.of(i)) big = std::max(big, std::fabs(f[j]));
    for (std::size_t o = 0; o < n_col; ++o) {
      Real exact = 0;
      for (const auto& t : op.columns[o].terms)
        exact += static_cast<Real>(t.coefficient) *
                 op.fields[static_cast<std::size_t>(t.component)].exact(outputs[t.output], particles.positions[i], particles.sides[i]);
      const Real e = std::fabs(lv.values[own * n_col + o] - exact);
      auto& x = a[o];
      ++x.particles;
      x.linf = std::max(x.linf, e);
      x.l1 += particles.volumes[i] * e;
      x.l2 += particles.volumes[i] * e * e;
      x.vol += particles.volumes[i];
      x.floor = std::max(x.floor, 64 * lv.diagnostics[own].cond * eps * big / std::pow(h, op.degree[o]));
    }
  }
  // Every rank's blocks, in block order (a block is on one rank only).
  std::string mine;
  for (const auto& [key, a] : acc)
    for (std::size_t o = 0; o < a.size(); ++o) {
      const BlockTerms bt{key.first, static_cast<std::int32_t>(key.second), static_cast<std::uint32_t>(o), a[o]};
      mine.append(reinterpret_cast<const char*>(&bt), sizeof bt);
    }
  std::vector<BlockTerms> blocks;
  for (const auto& theirs : ranks.all_gather(mine))
    for (std::size_t k = 0; k + sizeof(BlockTerms) <= theirs.size(); k += sizeof(BlockTerms)) {
      BlockTerms bt;
      std::memcpy(&bt, theirs.data() + k, sizeof bt);
      blocks.push_back(bt);
    }
  std::stable_sort(blocks.begin(), blocks.end(), [](const BlockTerms& x, const BlockTerms& y) { return x.block < y.block; });
  std::map<ParticleClass, std::vector<NormTerms>> total;
  for (const auto& bt : blocks) {
    auto& a = total[static_cast<ParticleClass>(bt.cls)];
    if (a.empty()) a.resize(n_col);
    auto& x = a[bt.column];
    x.linf = std::max(x.linf, bt.terms.linf);
    x.floor = std::max(x.floor, bt.terms.floor);
    x.l1 += bt.terms.l1;
    x.l2 += bt.terms.l2;
    x.vol += bt.terms.vol;
    x.particles += bt.terms.particles;
    x.not_evaluated += bt.terms.not_evaluated;
  }
  std::map<ParticleClass, std::vector<Norms>> norms;
  for (auto& [cls, a] : total) {
    auto& out = norms[cls];
    for (const auto& x : a) {
      Norms nm;
      nm.particles = x.particles;
      nm.not_evaluated = x.not_evaluated;
      nm.linf = static_cast<double>(x.linf);
      nm.l1 = x.vol > 0 ? static_cast<double>(x.l1 / x.vol) : 0;
      nm.l2 = x.vol > 0 ? static_cast<double>(std::sqrt(x.l2 / x.vol)) : 0;
      nm.floor = static_cast<double>(x.floor);
      out.push_back(nm);
    }
  }
  return norms;
}

/// The columns from the scheme's values on each component: sum_t coefficient_t value_t, NaN where
/// a component is; the diagnostics the worst over the components (the same stencil for all).
template <int Dim>
LevelValues<Dim> combine_columns(const StudyOperator<Dim>& op, std::size_t n_outputs, const std::vector<LevelValues<Dim>>& per_component) {
  const std::size_t n = per_component.front().diagnostics.size(), n_col = op.columns.size();
  LevelValues<Dim> out{std::vector<Real>(n * n_col), per_component.front().diagnostics};
  for (std::size_t i = 0; i < n; ++i) {
    for (const auto& c : per_component) {
      out.diagnostics[i].status = std::max(out.diagnostics[i].status, c.diagnostics[i].status);
      out.diagnostics[i].cond = std::max(out.diagnostics[i].cond, c.diagnostics[i].cond);
    }
    for (std::size_t o = 0; o < n_col; ++o) {
      Real v = 0;
      for (const auto& t : op.columns[o].terms)
        v += static_cast<Real>(t.coefficient) * per_component[static_cast<std::size_t>(t.component)].values[i * n_outputs + t.output];
      out.values[i * n_col + o] = v;
    }
  }
  return out;
}

/// The particles of level l (a periodic axis keeps its box: count 2^l particles; another keeps
/// its ends: (count - 1) 2^l + 1). A graded lattice keeps its stretch: the ratio of level l is
/// grading^(2^-l), so that 2^l spacings of level l span one of level 0 (to the order of the ratio's
/// logarithm) and h_j, following the local spacing, halves with dx everywhere.
CaseSpec level_case(const StudySpec& spec, int level) {
  CaseSpec c = spec.base;
  if (c.step > 1)
    throw InputError("convergence study on case '" + c.name + "': a sharp grading (step) cannot be refined keeping its ends; use grading");
  c.grading = std::pow(spec.base.grading, Real(1) / static_cast<Real>(1 << level));
  for (std::size_t a = 0; a < c.count.size(); ++a)
    c.count[a] = c.periodic[a] ? c.count[a] * (1 << level) : (c.count[a] - 1) * (1 << level) + 1;
  c.dx = spec.base.dx / static_cast<Real>(1 << level);
  c.seed = spec.base.seed + static_cast<std::uint64_t>(level);
  return c;
}

/// InputError unless the field takes the same value at every periodic image as at its original
/// (to 1e-12 of the field's scale, its largest magnitude over the whole level: a periodic field
/// sampled at shifted arguments).
template <int Dim>
void require_periodic_field(const ParticleSet<Dim, Real>& extended, const std::vector<Index>& origin, const LevelPart& part,
                            const PiecewisePolynomial<Dim, Real>& field, const std::vector<Real>& values, const std::string& what,
                            const Ranks& ranks) {
  Real scale = 0;
  for (std::size_t j = part.own_first; j < part.own_end; ++j) scale = std::max(scale, std::fabs(values[j]));
  scale = all_max(ranks, {scale}).front();
  for (std::size_t r = part.n_originals; r < extended.size(); ++r) {
    if (origin[r] < part.own_first || origin[r] >= part.own_end) continue;  // a halo particle's image: its rank checks it
    const Real at_image = field.derivative(MultiIndex<Dim>{}, extended.positions[r], extended.sides[r]);
    if (std::fabs(at_image - values[origin[r]]) > Real(1e-12) * std::max(scale, Real(1)))
      throw InputError(fmt::format("convergence study: the field {} is not periodic on the box: {} at particle {}, {} at its image "
                                   "(a periodic case needs a periodic field, e.g. sin(6.283185307179586*x))",
                                   what, format_significant(values[origin[r]], 10), part.global_index(origin[r]), format_significant(at_image, 10)));
  }
}

/// This rank's particles of level case c: one rank, the whole level (case_particles); more, the
/// rank's planes of the lattice along its last axis, in equal shares (none, and no particle, for
/// some ranks of a level with fewer planes than ranks), and every plane within the
/// support radius of them (the halo), generated from their indices in the whole. The radius is
/// the support of the largest h of the level (per-particle h) or of h. Throws InputError for what
/// cannot be decomposed.
template <int Dim>
ParticleSet<Dim, Real> level_particles(const CaseSpec& c, const geometry::Interface<Dim>* iface, const Kernel& kernel, Real h,
                                       const Ranks& ranks, LevelPart& part, Real& radius) {
  // Per-particle h from the volumes; the radius that of the largest h of the level (over the ranks).
  const auto give_h = [&](ParticleSet<Dim, Real>& set) {
    if (c.h_per_particle) give_case_smoothing_lengths(c, set, h);
  };
  const auto radius_of = [&](const ParticleSet<Dim, Real>& set) {
    Real largest = h;
    if (c.h_per_particle)
      largest = all_max(ranks, {set.h.empty() ? -std::numeric_limits<Real>::infinity() : *std::max_element(set.h.begin(), set.h.end())})
                    .front();
    return Real(kernel.support()) * largest;
  };
  std::size_t lattice_size = 1;
  for (int a = 0; a < Dim; ++a) lattice_size *= static_cast<std::size_t>(c.count[static_cast<std::size_t>(a)]);
  part.plane_size = lattice_size / static_cast<std::size_t>(c.count[Dim - 1]);
  part.n_planes = static_cast<std::size_t>(c.count[Dim - 1]);
  if (ranks.size() == 1) {
    auto set = case_particles<Dim>(c, iface);
    give_h(set);
    radius = radius_of(set);
    part.n_originals = part.own_end = part.n_whole = set.size();
    return set;
  }
  const std::string why = fmt::format("case '{}' on {} ranks: ", c.name, ranks.size());
  if (const auto no = why_not_decomposed(c, Dim); !no.empty()) throw InputError(why + no);
  const int planes = c.count[Dim - 1];
  const int first = static_cast<int>(static_cast<long>(planes) * ranks.rank() / ranks.size());
  const int end = static_cast<int>(static_cast<long>(planes) * (ranks.rank() + 1) / ranks.size());
  part.n_whole = lattice_size;
  if (first == end) {
    // More ranks than planes (a coarse level): this rank owns no plane and holds no particle; it
    // takes part in the level's reductions with nothing.
    radius = radius_of(ParticleSet<Dim, Real>{});
    part.n_originals = part.own_first = part.own_end = 0;
    return {};
  }
  std::array<int, Dim> counts{};
  for (int a = 0; a < Dim; ++a) counts[static_cast<std::size_t>(a)] = c.count[static_cast<std::size_t>(a)];
  const auto make = [&](int lo, int hi) {
    LatticePart lp{Dim - 1, lo, hi, &part.global};
    auto set = lattice_part<Dim, Real>(counts, c.dx, c.grading, Vec<Dim, Real>::Zero(), lp);
    if (c.perturbation > 0) perturb_part(set, c.perturbation * c.dx, c.seed, std::span<const std::size_t>(part.global));
    if (c.is_periodic()) wrap_into_box(set, case_periodic_box<Dim>(c));
    if (iface) set.sides = geometry::classify_sides<Dim, Real>(set.positions, *iface);
    return set;
  };
  radius = Real(kernel.support()) * h;
  if (c.h_per_particle) {  // the radius first: the largest h of the level, from the own planes
    auto own = make(first, end);
    give_h(own);
    radius = radius_of(own);
  }
  // The halo: every plane whose particles (moved by at most the perturbation) can lie within the
  // radius of an own particle, and one more. The canary of the decomposition's tests narrows it
  // (MFV_TEST_HALO_SCALE < 1), which the check below must catch.
  const std::vector<Real> z = lattice_axis<Real>(planes, c.dx, c.grading, 0).coordinate;  // the planes, as the generator places them
  const Real moved = c.perturbation * c.dx;
  const char* canary = std::getenv("MFV_TEST_HALO_SCALE");
  const Real reach = canary ? radius * static_cast<Real>(std::atof(canary)) : radius + 2 * moved;
  int lo = first, hi = end;
  while (lo > 0 && z[static_cast<std::size_t>(lo)] > z[static_cast<std::size_t>(first)] - reach) --lo;
  while (hi < planes && z[static_cast<std::size_t>(hi - 1)] < z[static_cast<std::size_t>(end - 1)] + reach) ++hi;
  if (!canary) lo = std::max(0, lo - 1), hi = std::min(planes, hi + 1);
  auto set = make(lo, hi);
  give_h(set);
  part.n_originals = set.size();
  part.own_first = static_cast<std::size_t>(first - lo) * part.plane_size;
  part.own_end = static_cast<std::size_t>(end - lo) * part.plane_size;
  // The check: no particle outside the halo within the radius of an own one.
  Real own_lo = std::numeric_limits<Real>::infinity(), own_hi = -own_lo;
  for (std::size_t i = part.own_first; i < part.own_end; ++i) {
    own_lo = std::min(own_lo, set.positions[i][Dim - 1]);
    own_hi = std::max(own_hi, set.positions[i][Dim - 1]);
  }
  if ((lo > 0 && z[static_cast<std::size_t>(lo - 1)] + moved >= own_lo - radius) ||
      (hi < planes && z[static_cast<std::size_t>(hi)] - moved <= own_hi + radius))
    throw std::logic_error(fmt::format("{}the halo of planes {}..{} around the own planes {}..{} is narrower than the support radius {}",
                                       why, lo, hi - 1, first, end - 1, format_significant(radius, 6)));
  return set;
}

/// Level `level` of the study: its lattice (level_case), h, and the norms of the operator's
/// columns; on every rank the same level (the norms reduced over the ranks).
template <int Dim>
StudyLevel run_level(const StudySpec& spec, const StudyOperator<Dim>& op, const Kernel& kernel,
                     const geometry::Interface<Dim>* iface, const std::vector<std::string>& field_names, int level,
                     const Progress& progress, const Ranks& ranks) {
  const auto t0 = std::chrono::steady_clock::now();
  const CaseSpec c = level_case(spec, level);
  const Real h0 = spec.base.h_for(kernel.support());
  const Real h = spec.fixed_h ? h0 : c.h_for(kernel.support());
  LevelPart part;
  Real radius = 0;
  auto particles = level_particles<Dim>(c, iface, kernel, h, ranks, part, radius);
  const std::size_t n = part.n_originals;
  Smoothing<Real> smoothing(h);
  if (c.h_per_particle) smoothing = Smoothing<Real>::variable(c.h_mode, h);  // h following the level's local spacing
  // The box whose faces cut supports: the whole level's, over the ranks.
  std::optional<Extent<Dim, Real>> extent;
  if (ranks.size() > 1) {
    std::vector<long double> lo(Dim, std::numeric_limits<Real>::infinity()), hi(Dim, -std::numeric_limits<Real>::infinity());
    for (std::size_t i = part.own_first; i < part.own_end; ++i)
      for (int a = 0; a < Dim; ++a) {
        lo[static_cast<std::size_t>(a)] = std::min(lo[static_cast<std::size_t>(a)], particles.positions[i][a]);
        hi[static_cast<std::size_t>(a)] = std::max(hi[static_cast<std::size_t>(a)], particles.positions[i][a]);
      }
    lo = all_min(ranks, lo);
    hi = all_max(ranks, hi);
    extent.emplace();
    for (int a = 0; a < Dim; ++a) extent->lo[a] = lo[static_cast<std::size_t>(a)], extent->hi[a] = hi[static_cast<std::size_t>(a)];
  }
  const Extent<Dim, Real>* ext = extent ? &*extent : nullptr;
  std::vector<Index> origin;
  if (c.is_periodic()) particles = with_periodic_images(particles, case_periodic_box<Dim>(c), radius, "case '" + c.name + "'", &origin);
  // Lists for the own particles only: a halo particle's or a periodic image's list is never read
  // (an own particle's stencil, class, reach and floor read its own list alone).
  std::vector<Index> own;
  if (part.own_end - part.own_first < particles.size()) {
    own.resize(part.own_end - part.own_first);
    std::iota(own.begin(), own.end(), static_cast<Index>(part.own_first));
  }
  auto neighbors = find_neighbors_for<Dim, Real>(particles, kernel, smoothing, own);
  own = {};
  std::vector<int> blocked;
  const auto& scheme = *op.scheme;
  if (iface && iface->visibility) {
    if (find_external(scheme.name()))
      throw InputError("convergence study of '" + scheme.name() + "' on case '" + spec.base.name +
                       "': its neighbour lists are filtered by visibility (a crack), which the subprocess protocol cannot pass on");
    neighbors = geometry::filter_by_visibility<Dim, Real>(neighbors, particles.positions, *iface, &blocked);
  }
  auto classes = c.h_per_particle
                     ? classify_particles<Dim, Real>(particles, neighbors,
                                                     std::span<const Real>(support_reach<Real>(support_radii(particles, kernel), neighbors, c.h_mode)),
                                                     blocked.empty() ? nullptr : &blocked, c.periodic, ext)
                     : classify_particles(particles, neighbors, radius, blocked.empty() ? nullptr : &blocked, c.periodic, ext);
  classes.resize(n);
  // The scheme on each component in turn as the field f (its exact gradient as the prior one),
  // sampled at the originals and copied to their images.
  std::vector<LevelValues<Dim>> per_component;
  std::vector<std::vector<Real>> component_values;
  for (std::size_t k = 0; k < op.fields.size(); ++k) {
    {  // (the originals' copy is freed before the evaluation)
      ParticleSet<Dim, Real> originals;
      originals.positions.assign(particles.positions.begin(), particles.positions.begin() + static_cast<long>(n));
      originals.volumes.assign(particles.volumes.begin(), particles.volumes.begin() + static_cast<long>(n));
      originals.sides.assign(particles.sides.begin(), particles.sides.begin() + static_cast<long>(n));
      originals.sides_given = particles.sides_given;
      sample_field(originals, "f", op.fields[k], true);
      for (const auto& name : originals.field_names) {
        auto& col = particles.set_field(name);
        const auto& from = originals.field(name);
        for (std::size_t r = 0; r < particles.size(); ++r) col[r] = from[origin.empty() ? r : origin[r]];
      }
    }
    if (c.is_periodic()) require_periodic_field(particles, origin, part, op.fields[k], particles.field("f"), field_names[k], ranks);
    per_component.push_back(evaluate_level<Dim>(scheme, particles, neighbors, kernel, smoothing, part, level, spec.levels, progress));
    component_values.push_back(particles.field("f"));
  }
  // The columns: the scheme's own outputs in order (the derivatives) are its values, moved;
  // anything else combined.
  bool own_outputs = op.fields.size() == 1 && op.columns.size() == scheme.outputs().size();
  for (std::size_t o = 0; own_outputs && o < op.columns.size(); ++o)
    own_outputs = op.columns[o].terms.size() == 1 && op.columns[o].terms[0].output == o && op.columns[o].terms[0].coefficient == 1;
  const auto values = own_outputs ? std::move(per_component.front()) : combine_columns(op, scheme.outputs().size(), per_component);
  per_component.clear();
  StudyLevel lv;
  lv.dx = static_cast<double>(c.dx);
  lv.h = static_cast<double>(h);
  lv.n_particles = part.n_whole;
  lv.norms = level_norms<Dim>(particles, part, neighbors, classes, op, component_values, values, smoothing, ranks);
  std::uint64_t bytes = 0;
  const std::uint64_t per_particle = sizeof(Vec<Dim, Real>) + sizeof(Real) + sizeof(int) + (particles.h.empty() ? 0 : sizeof(Real)) +
                                     particles.fields.size() * sizeof(Real) + sizeof(std::size_t) +
                                     (own_outputs ? 0 : op.fields.size() * (scheme.outputs().size() * sizeof(Real) + sizeof(Diagnostics<Real>))) +
                                     op.columns.size() * sizeof(Real) + sizeof(Diagnostics<Real>) + sizeof(ParticleClass) +
                                     op.fields.size() * sizeof(Real);  // the field's values per component
  for (std::size_t i = part.own_first; i < part.own_end; ++i) bytes += per_particle + neighbors.of(i).size() * sizeof(Index);
  for (const auto& theirs : ranks.all_gather(std::to_string(bytes))) lv.bytes += std::stoull(theirs);
  lv.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return lv;
}

/// Orders per class and column, over the levels where the class occurs at every level, judged
/// against the expected order (claim + 1 - |a|, the claim of a column the lowest of the outputs it
/// reads; 0 at fixed h; or the study's override).
template <int Dim>
void fit_study_orders(const StudyOperator<Dim>& op, StudyResult& res) {
  const auto& spec = res.spec;
  const auto& scheme = *op.scheme;
  const auto outputs = scheme.outputs();
  const auto claims_piecewise = scheme.piecewise_by_side();
  for (const auto cls : spec.base.classes) {
    bool everywhere = true;
    for (const auto& lv : res.levels) everywhere = everywhere && lv.norms.count(cls) && lv.norms.at(cls)[0].particles > 0;
    if (!everywhere) continue;
    auto& fits = res.orders[cls];
    for (std::size_t o = 0; o < op.columns.size(); ++o) {
      std::vector<double> hs, e2, einf, fl;
      for (const auto& lv : res.levels) {
        hs.push_back(spec.fixed_h ? lv.dx : lv.h);
        e2.push_back(lv.norms.at(cls)[o].l2);
        einf.push_back(lv.norms.at(cls)[o].linf);
        fl.push_back(lv.norms.at(cls)[o].floor);
      }
      OrderFit fit = fit_orders(hs, e2, fl);
      fit.least_squares_linf = fit_orders(hs, einf, fl).least_squares;
      const auto it = spec.expected.find(res.outputs[o]);
      if (it != spec.expected.end()) {
        fit.expected = it->second;
      } else if (spec.fixed_h) {
        fit.expected = 0;  // dx -> 0 at fixed h: the error tends to the smoothing error
      } else {
        int claim = std::numeric_limits<int>::max();
        for (const auto& t : op.columns[o].terms) claim = std::min(claim, scheme.claimed_degree(outputs[t.output]));
        if (cls == ParticleClass::interface && !claims_piecewise) claim = -1;
        fit.expected = claim + 1 - res.output_degree[o];
      }
      fit.two_sided = std::find(spec.two_sided.begin(), spec.two_sided.end(), to_string(cls)) != spec.two_sided.end();
      fit.within_band = fit.n_used >= 2 && (fit.two_sided ? std::fabs(fit.least_squares - fit.expected) <= spec.band
                                                          : fit.least_squares >= fit.expected - spec.band);
      // Exact to round-off at every level (reproduced field): no order to measure; passes if
      // the scheme claims the field.
      if (fit.n_used < 2 && fit.why.find("round-off") != std::string::npos) fit.within_band = true;
      if (!fit.within_band && fit.n_used >= 2) refine_verdict(fit, hs, e2, fl, spec.band, res.levels.back().n_particles, res.dimension);
      fits.push_back(fit);
    }
  }
}

template <int Dim>
StudyResult run_study_dim(const StudySpec& spec, const Progress& progress, const Ranks& ranks) {
  StudyResult res;
  res.spec = spec;
  res.dimension = Dim;
  const auto kernel = Kernel::from_name(spec.kernel);
  StudyOperator<Dim> op;
  op.scheme = separate_operator_scheme<Dim>(spec.scheme, spec.op);
  if (!op.scheme) op.scheme = find_scheme<Dim>(spec.scheme);
  check_kernel_supports(kernel, op.scheme->kernel_order(), op.scheme->name());
  const auto outputs = op.scheme->outputs();
  op.columns = operator_columns<Dim>(spec.scheme, outputs, spec.op);
  const int n_components = operator_components(spec.op, Dim);
  std::vector<std::string> field_names;
  if (n_components == 1) {
    op.fields.push_back(reference_field<Dim>(spec.field));
    field_names.push_back("'" + spec.field.describe() + "'");
  } else {
    if (static_cast<int>(spec.components.size()) != n_components)
      throw InputError(fmt::format("convergence study of the {}: expected {} field components (one per axis), got {}", to_string(spec.op),
                                   n_components, spec.components.size()));
    for (std::size_t k = 0; k < spec.components.size(); ++k) {
      op.fields.push_back(reference_field<Dim>(spec.components[k]));
      field_names.push_back(fmt::format("component {} '{}'", "uvw"[k], spec.components[k].describe()));
    }
  }
  for (const auto& q : op.columns) {
    res.outputs.push_back(q.name);
    op.degree.push_back(outputs[q.terms.front().output].order());
    res.output_degree.push_back(op.degree.back());
  }
  for (const auto& [name, v] : spec.expected)
    if (std::find(res.outputs.begin(), res.outputs.end(), name) == res.outputs.end())
      throw InputError("convergence study: expected order given for '" + name + "', not an output of " + spec.scheme +
                       (spec.op == Operator::derivatives ? std::string() : std::string(" (the ") + to_string(spec.op) + ")"));
  const auto iface = spec.base.interface ? make_interface<Dim>(*spec.base.interface) : nullptr;
  if (iface && spec.base.is_periodic()) throw InputError("case '" + spec.base.name + "': periodic with an interface (an interface is not periodic)");
  for (int level = 0; level < spec.levels; ++level)
    res.levels.push_back(run_level<Dim>(spec, op, kernel, iface.get(), field_names, level, progress, ranks));
  fit_study_orders<Dim>(op, res);
  return res;
}

}  // namespace

namespace {

/// The least-squares slope of log e against log h over the levels `used`.
double slope_over(const std::vector<double>& h, const std::vector<double>& e, std::span<const std::size_t> used) {
  double sx = 0, sy = 0, sxx = 0, sxy = 0, m = 0;
  for (const std::size_t k : used) {
    const double x = std::log(h[k]), y = std::log(e[k]);
    sx += x, sy += y, sxx += x * x, sxy += x * y, m += 1;
  }
  return (m * sxy - sx * sy) / (m * sxx - sx * sx);
}

/// The levels whose error is above 100x its round-off floor.
std::vector<std::size_t> usable_levels(const std::vector<double>& e, const std::vector<double>& floor) {
  std::vector<std::size_t> usable;
  for (std::size_t k = 0; k < e.size(); ++k)
    if (std::isfinite(e[k]) && e[k] > 100 * floor[k]) usable.push_back(k);
  return usable;
}

}  // namespace

void refine_verdict(OrderFit& fit, const std::vector<double>& h, const std::vector<double>& e, const std::vector<double>& floor, double band,
                    std::size_t finest_particles, int dimension) {
  const auto usable = usable_levels(e, floor);
  if (usable.size() < 3) return;
  const double tol = band / 2;
  const auto pair = [&](std::size_t u) { return std::log(e[usable[u]] / e[usable[u + 1]]) / std::log(h[usable[u]] / h[usable[u + 1]]); };
  std::size_t from = usable.size() - 2;
  while (from > 0 && std::fabs(pair(from - 1) - pair(from)) <= tol) --from;
  const std::span<const std::size_t> settled(usable.data() + from, usable.size() - from);
  if (settled.size() >= 3) {
    fit.least_squares = slope_over(h, e, settled);
    fit.first_level = static_cast<int>(settled.front());
    fit.n_used = static_cast<int>(settled.size());
    fit.within_band = fit.two_sided ? std::fabs(fit.least_squares - fit.expected) <= band : fit.least_squares >= fit.expected - band;
    fit.why += fmt::format("{}asymptotic range: levels {}..{}, where the pairwise orders settled (within {:g} of each other)",
                           fit.why.empty() ? "" : "; ", settled.front(), settled.back(), tol);
    return;
  }
  // Not settled. Inconclusive where the refinement is arriving: the finest pairwise order within
  // the band, or the changes of the pairwise order shrinking by a steady ratio q < 1 towards a
  // limit within it (last + d q / (1 - q)); then with the levels until a change is at most tol,
  // |d| q^m <= tol. Otherwise a failure.
  const std::size_t n = usable.size();
  const double last = pair(n - 2), before = pair(n - 3);
  const double d1 = last - before;
  const auto inside = [&](double p) { return fit.two_sided ? std::fabs(p - fit.expected) <= band : p >= fit.expected - band; };
  double q = std::nan("");
  if (n >= 4) q = d1 / (before - pair(n - 4));
  const bool shrinking = q > 0 && q < 1;
  if (!inside(last) && !(shrinking && inside(last + d1 * q / (1 - q)))) {
    fit.why += fmt::format("{}not settled (the last two pairwise orders {} and {}), and not arriving: the finest is outside the band{}",
                           fit.why.empty() ? "" : "; ", format_significant(before, 3), format_significant(last, 3),
                           shrinking ? fmt::format(" and its changes shrink towards {}, outside too", format_significant(last + d1 * q / (1 - q), 3))
                           : n < 4   ? std::string(" (three usable levels: one change, no rate to extrapolate)")
                                     : std::string(" and its changes do not shrink"));
    return;
  }
  std::string more = "at least one more level";
  if (shrinking) {
    const int m = std::max(1, static_cast<int>(std::ceil(std::log(tol / std::fabs(d1)) / std::log(q))));
    more = fmt::format("about {} more level{} at the rate they shrink ({} then {}: ratio {}), the finest with about {:.3g} particles", m,
                       m > 1 ? "s" : "", format_significant(before - pair(n - 4), 2), format_significant(d1, 2), format_significant(q, 2),
                       static_cast<double>(finest_particles) * std::pow(2.0, dimension * m));
  }
  fit.inconclusive = true;
  fit.why += fmt::format("{}inconclusive: the pairwise orders have not settled (the last two, {} and {}, differ by more than {:g}); "
                         "settling would take {}",
                         fit.why.empty() ? "" : "; ", format_significant(before, 3), format_significant(last, 3), tol, more);
}

OrderFit fit_orders(const std::vector<double>& h, const std::vector<double>& e, const std::vector<double>& floor) {
  OrderFit fit;
  const std::size_t n = h.size();
  fit.pairwise.assign(n > 0 ? n - 1 : 0, std::nan(""));
  for (std::size_t k = 0; k + 1 < n; ++k)
    if (e[k] > 0 && e[k + 1] > 0) fit.pairwise[k] = std::log(e[k] / e[k + 1]) / std::log(h[k] / h[k + 1]);
  const auto usable = usable_levels(e, floor);
  std::string at_floor;
  for (std::size_t k = 0, u = 0; k < n; ++k) {
    if (u < usable.size() && usable[u] == k) ++u;
    else at_floor += (at_floor.empty() ? "" : ", ") + std::to_string(k);
  }
  if (!at_floor.empty()) fit.why = "level(s) " + at_floor + " at the round-off floor; ";
  if (usable.size() < 2) {
    fit.why += "fewer than two levels above the round-off floor";
    fit.least_squares = std::nan("");
    return fit;
  }
  // The asymptotic range: from the finest usable level towards coarser ones while each new
  // level's pairwise order stays within 0.5 of the fit so far.
  const auto lsq = [&](std::size_t from) { return slope_over(h, e, std::span<const std::size_t>(usable).subspan(from)); };
  std::size_t from = usable.size() - 2;
  double slope = lsq(from);
  while (from > 0) {
    const std::size_t a = usable[from - 1], b = usable[from];
    const double pair = std::log(e[a] / e[b]) / std::log(h[a] / h[b]);
    if (std::fabs(pair - slope) > 0.5) break;
    --from;
    slope = lsq(from);
  }
  fit.least_squares = slope;
  fit.first_level = static_cast<int>(usable[from]);
  fit.n_used = static_cast<int>(usable.size() - from);
  if (from > 0) fit.why += "level(s) before " + std::to_string(usable[from]) + " pre-asymptotic (pairwise order off by > 0.5)";
  return fit;
}

std::string study_label(const StudySpec& spec) {
  return spec.op == Operator::derivatives ? spec.scheme : spec.scheme + " " + to_string(spec.op);
}

std::string why_not_decomposed(const CaseSpec& c, int dim) {
  if (c.walls > 0) return "wall particles are not decomposed (run it on one rank)";
  if (c.interface && c.on_interface) return "particles on the interface are not decomposed (run it on one rank)";
  if (c.shuffle) return "a shuffled lattice is not decomposed (run it on one rank)";
  if (dim >= 1 && dim <= 3 && c.periodic[static_cast<std::size_t>(dim - 1)])
    return fmt::format("the lattice is decomposed along its last axis {}, which must not be periodic", "xyz"[dim - 1]);
  return {};
}

StudyResult run_study(const StudySpec& spec, const Progress& progress, const Ranks& ranks) {
  if (spec.base.generator != "lattice") throw InputError("convergence study: case '" + spec.base.name + "' is not a lattice");
  if (spec.levels < 2 || spec.levels > 12) throw InputError("convergence study: levels must be 2..12");
  switch (spec.base.dimension) {
    case 1: return run_study_dim<1>(spec, progress, ranks);
    case 2: return run_study_dim<2>(spec, progress, ranks);
    default: return run_study_dim<3>(spec, progress, ranks);
  }
}

Gci grid_convergence_index(double h1, double h2, double h3, double phi1, double phi2, double phi3) {
  Gci g;
  g.r21 = h2 / h1;
  g.r32 = h3 / h2;
  const double e21 = phi2 - phi1, e32 = phi3 - phi2;
  const double s = e32 / e21 >= 0 ? 1 : -1;
  g.oscillatory = s < 0;
  double p = std::fabs(std::log(std::fabs(e32 / e21))) / std::log(g.r21);
  for (int it = 0; it < 200; ++it) {
    const double q = std::log((std::pow(g.r21, p) - s) / (std::pow(g.r32, p) - s));
    const double next = std::fabs(std::log(std::fabs(e32 / e21)) + q) / std::log(g.r21);
    if (std::fabs(next - p) < 1e-12) {
      p = next;
      g.converged = true;
      break;
    }
    p = next;
  }
  g.p = p;
  const double rp = std::pow(g.r21, p);
  g.phi_ext = (rp * phi1 - phi2) / (rp - 1);
  g.e_a = std::fabs((phi1 - phi2) / phi1);
  g.e_ext = std::fabs((g.phi_ext - phi1) / g.phi_ext);
  g.gci_fine = 1.25 * g.e_a / (rp - 1);
  return g;
}

std::string study_markdown(const StudyResult& r, bool with_time) {
  std::string periodic;
  for (std::size_t a = 0; a < 3; ++a)
    if (r.spec.base.periodic[a]) periodic += std::string(periodic.empty() ? ", periodic in " : ", ") + "xyz"[a];
  std::string md = fmt::format("### {} with {} on case '{}' ({}D, {}{})\n\n", study_label(r.spec), r.spec.kernel, r.spec.base.name,
                               r.dimension, r.spec.fixed_h ? "dx -> 0 at fixed h" : "dx/h fixed", periodic);
  if (r.spec.op != Operator::derivatives) {
    md += "Field: ";
    if (r.spec.components.empty()) md += "`" + r.spec.field.describe() + "`";
    for (std::size_t k = 0; k < r.spec.components.size(); ++k)
      md += fmt::format("{}{} = `{}`", k ? ", " : "", "uvw"[k], r.spec.components[k].describe());
    md += ".\n\n";
  }
  // The perturbation of level l is drawn from SplitMix64(seed + l) (run_study): recorded here so
  // that every level can be regenerated (`mfverify generate lattice ... --perturb --seed`).
  md += with_time ? "| level | particles | dx | h | perturbation (x dx) | seed | not evaluated | seconds |\n|---|---|---|---|---|---|---|---|\n"
                  : "| level | particles | dx | h | perturbation (x dx) | seed | not evaluated |\n|---|---|---|---|---|---|---|\n";
  for (std::size_t l = 0; l < r.levels.size(); ++l) {
    std::size_t missing = 0;  // particles without a value (singular or ill-conditioned), output 0 of every class
    for (const auto& [cls, norms] : r.levels[l].norms)
      if (!norms.empty()) missing += norms.front().not_evaluated;
    const bool random = r.spec.base.perturbation > 0;
    md += fmt::format("| {} | {} | {:.4g} | {:.4g} | {} | {} | {} |{}\n", l, r.levels[l].n_particles, r.levels[l].dx, r.levels[l].h,
                      random ? format_significant(static_cast<double>(r.spec.base.perturbation), 6) : std::string("0"),
                      random ? std::to_string(r.spec.base.seed + l) : std::string("-"), missing,
                      with_time ? fmt::format(" {:.2f} |", r.levels[l].seconds) : std::string());
  }
  md += "\n";
  for (const auto& [cls, fits] : r.orders) {
    md += fmt::format("**{}** — L2 per level, pairwise orders, least-squares order over the asymptotic range (of L2; "
                      "of Linf for information), expected order (claim + 1 - |a|), verdict:\n\n",
                      to_string(cls));
    md += "| output | L2 per level | Linf (finest) | L1 (finest) | pairwise (L2) | least squares (L2) | (Linf) | expected | band | levels fitted (left out: why) |\n";
    md += "|---|---|---|---|---|---|---|---|---|---|\n";
    for (std::size_t o = 0; o < fits.size(); ++o) {
      std::string linf, pair;
      for (const auto& lv : r.levels) linf += (linf.empty() ? "" : ", ") + format_significant(lv.norms.at(cls)[o].l2, 3);
      for (const double p : fits[o].pairwise) pair += (pair.empty() ? "" : ", ") + (std::isnan(p) ? std::string("-") : format_significant(p, 3));
      const auto& fin = r.levels.back().norms.at(cls)[o];
      const auto num = [](double v) { return std::isnan(v) ? std::string("-") : format_significant(v, 3); };
      const std::string used = fits[o].n_used >= 2 ? fmt::format("{}..{}", fits[o].first_level, r.levels.size() - 1) : "none";
      std::string why = fits[o].why;
      for (auto& ch : why)
        if (ch == '|') ch = '/';
      md += fmt::format("| {} | {} | {} | {} | {} | {} | {} | {:g} | {} | {}{} |\n", r.outputs[o], linf, format_significant(fin.linf, 3),
                        format_significant(fin.l1, 3), pair, num(fits[o].least_squares), num(fits[o].least_squares_linf),
                        fits[o].expected,
                        fits[o].within_band ? (fits[o].two_sided ? "within" : "at least") : fits[o].inconclusive ? "*inconclusive*" : "**OUTSIDE**", used,
                        why.empty() ? "" : " (" + why + ")");
    }
    md += "\n";
  }
  return md;
}

}  // namespace mfv::verify
