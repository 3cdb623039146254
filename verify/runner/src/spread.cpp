#include "spread.hpp"

#include "mfv/verify/ranks/wire.hpp"

#include <stdexcept>

namespace mfv::verify {

// The members of what crosses between ranks, named once for both directions (wire.hpp). A member
// added to one of these structs must be added here: the round-trip test fills every member.
template <typename A>
void describe(A& a, ConvergenceNumbers::Level& l) {
  a(l.dx, l.h, l.l2, l.linf, l.particles);
}

template <typename A>
void describe(A& a, ConvergenceNumbers& c) {
  a(c.observed, c.observed_linf, c.expected, c.band, c.two_sided, c.pairwise, c.levels);
}

template <typename A>
void describe(A& a, CheckResult& r) {
  a(r.id, r.type, r.case_name, r.kernel, r.scheme, r.particle_class, r.derivative, r.dimension, r.claimed, r.achieved,
    r.achieved_is_lower_bound, r.better, r.status, r.worst_ratio, r.n_particles, r.n_not_evaluated, r.message, r.skip,
    r.scheme_named_by_suite, r.user, r.convergence);
}

template <typename A>
void describe(A& a, ReferenceEntry& e) {
  a(e.id, e.case_name, e.kernel, e.scheme, e.output, e.particle, e.h, e.value, e.tolerance, e.cond, e.status, e.cond_tolerance);
}

template <typename A>
void describe(A& a, ParticleMap& m) {
  a(m.id, m.dimension, m.positions, m.particle_class, m.outputs, m.achieved, m.ratio);
}

namespace detail {

template <typename A>
void describe(A& a, Contribution& c) {
  a(c.checks, c.maps, c.computed_refs, c.canary_runs, c.canary_failures, c.dimension_of_case);
}

namespace {

Contribution take(Context& sub) {
  Contribution c;
  c.checks = std::move(sub.result.checks);
  c.maps = std::move(sub.result.maps);
  c.computed_refs = std::move(sub.computed_refs);
  c.canary_runs = std::move(sub.canary_runs);
  c.canary_failures = std::move(sub.canary_failures);
  c.dimension_of_case = std::move(sub.dimension_of_case);
  return c;
}

}  // namespace

std::string to_bytes(const Contribution& c) {
  WireWriter w;
  w(c);
  return w.take();
}

Contribution contribution_from_bytes(std::string_view bytes) {
  WireReader r(bytes);
  Contribution c;
  r(c);
  if (!r.done()) throw std::length_error("wire: bytes after a contribution");
  return c;
}

std::vector<Contribution> spread(const Context& ctx, std::size_t n, const std::function<void(Context&, std::size_t)>& task,
                                 const Ranks& ranks) {
  const auto p = static_cast<std::size_t>(ranks.size()), me = static_cast<std::size_t>(ranks.rank());
  std::vector<Contribution> mine;
  for (std::size_t i = me; i < n; i += p) {
    RunResult result;
    Context sub{ctx.suite, ctx.sel, result, {}, {}, {}, {}, ctx.particle_maps};
    task(sub, i);
    mine.push_back(take(sub));
  }
  if (p == 1) return mine;
  WireWriter w;
  w(mine);
  const auto all = ranks.all_gather(w.bytes());
  std::vector<std::vector<Contribution>> by_rank(p);
  for (std::size_t r = 0; r < p; ++r) {
    WireReader in(all[r]);
    in(by_rank[r]);
    if (!in.done() || by_rank[r].size() != (n > r ? (n - r + p - 1) / p : 0))
      throw std::logic_error("spread: a rank's contributions do not match its tasks");
  }
  std::vector<Contribution> out;
  out.reserve(n);
  for (std::size_t i = 0; i < n; ++i) out.push_back(std::move(by_rank[i % p][i / p]));
  return out;
}

void merge(Context& ctx, Contribution&& c) {
  auto& checks = ctx.result.checks;
  checks.insert(checks.end(), std::make_move_iterator(c.checks.begin()), std::make_move_iterator(c.checks.end()));
  auto& maps = ctx.result.maps;
  maps.insert(maps.end(), std::make_move_iterator(c.maps.begin()), std::make_move_iterator(c.maps.end()));
  for (auto& [file, entries] : c.computed_refs) {
    auto& bucket = ctx.computed_refs[file];
    bucket.insert(bucket.end(), std::make_move_iterator(entries.begin()), std::make_move_iterator(entries.end()));
  }
  for (const auto& [name, runs] : c.canary_runs) ctx.canary_runs[name] += runs;
  for (auto& [name, failures] : c.canary_failures) {
    auto& to = ctx.canary_failures[name];
    to.insert(to.end(), std::make_move_iterator(failures.begin()), std::make_move_iterator(failures.end()));
  }
  for (const auto& [name, dim] : c.dimension_of_case) ctx.dimension_of_case[name] = dim;
}

void run_cases(Context& ctx, const Ranks& ranks) {
  for (auto& c : spread(ctx, ctx.suite.cases.size(), run_case, ranks)) merge(ctx, std::move(c));
}

}  // namespace detail
}  // namespace mfv::verify
