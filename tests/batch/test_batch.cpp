// The batch evaluators (mfv/batch/batch.hpp) against the generic evaluate(): the same
// operators, so the same diagnostics and values equal to round-off; bit-identical results for
// any thread count, for both engines.
#define BOOST_TEST_MODULE batch
#include "test_support.hpp"

#include "mfv/core/error.hpp"
#include "mfv/neighbors/neighbor_lists.hpp"
#include "mfv/particles/generators.hpp"
#include "mfv/batch/batch.hpp"
#include "mfv/schemes/scheme.hpp"

#include <omp.h>

#include <cmath>
#include <string>
#include <vector>

namespace {

/// A lattice of per_axis^Dim particles in the unit box, perturbed by `amplitude` dx (0: exact),
/// with a smooth field f and sides (x > 0.5).
template <int Dim, typename S>
mfv::ParticleSet<Dim, S> perturbed(int per_axis, std::uint64_t seed, double amplitude = 0.2) {
  std::array<int, Dim> counts{};
  counts.fill(per_axis);
  const S dx = S(1) / S(per_axis);
  auto set = mfv::lattice<Dim, S>(counts, dx, mfv::Vec<Dim, S>::Zero());
  if (amplitude > 0) mfv::perturb(set, S(amplitude) * dx, seed);
  auto& f = set.set_field("f");
  for (std::size_t j = 0; j < set.size(); ++j) {
    S v = 1;
    for (int a = 0; a < Dim; ++a) v *= std::cos(S(1 + a) * set.positions[j][a] + S(0.2));
    f[j] = v;
    set.sides[j] = set.positions[j][0] > S(0.5) ? 1 : 0;  // only counted (n_same_side)
  }
  return set;
}

/// The checks of compare(): `batch` (the batch or the packed evaluation) against the generic one.
template <int Dim, typename S>
void check_against(const mfv::Evaluation<Dim, S>& batch, const mfv::Evaluation<Dim, S>& generic, const std::string& what,
                   S h) {
  BOOST_TEST_REQUIRE(batch.outputs == generic.outputs);
  BOOST_TEST_REQUIRE(batch.targets == generic.targets);
  const S eps = std::numeric_limits<S>::epsilon();
  int checked = 0;
  for (std::size_t t = 0; t < generic.targets.size(); ++t) {
    const auto& db = batch.diagnostics[t];
    const auto& dg = generic.diagnostics[t];
    BOOST_TEST_CONTEXT(what << " " << Dim << "D particle " << t) {
      BOOST_TEST(db.n_neighbors == dg.n_neighbors);
      BOOST_TEST(db.n_same_side == dg.n_same_side);
      BOOST_TEST((db.status == dg.status));
      BOOST_TEST(db.n_unknowns == dg.n_unknowns);
      BOOST_TEST(db.n_used == dg.n_used);
      if (dg.status != mfv::SolveStatus::ok) continue;
      BOOST_TEST(std::fabs(db.cond - dg.cond) <= S(64) * eps * dg.cond * dg.cond);
      const S base = S(8) * S(dg.n_neighbors) * eps * dg.cond;
      for (std::size_t c = 0; c < generic.outputs.size(); ++c) {
        const S tol = base * (c == 0 ? S(1) : S(1) / h);
        BOOST_TEST(std::fabs(batch.value(t, c) - generic.value(t, c)) <= tol);
      }
      ++checked;
    }
  }
  BOOST_TEST(checked > static_cast<int>(generic.targets.size()) / 2);
}

/// x87's tag word (0xffff: every register empty), read with fnstenv; 0xffff where there is no x87.
unsigned x87_tag_word() {
#if defined(__x86_64__) && (defined(__GNUC__) || defined(__clang__))
  unsigned short env[14];
  asm volatile("fnstenv %0\n\tfldenv %0" : "=m"(env));
  return env[4];
#else
  return 0xffff;
#endif
}

/// After an evaluation: the x87 state is empty (tag word 0xffff) and a long double sum is right.
/// GCC 12 once moved 64-bit values of the double loops through MMX registers without emms
/// (generic x86-64, 8 lanes): the x87 stack was left full, and every later long double
/// operation of the process gave NaN (docs/robustness.md, "Other architectures").
void check_x87_left_empty(const std::string& what) {
  volatile long double one = 1;
  BOOST_TEST_CONTEXT(what << ": the x87 state after it") {
    BOOST_TEST(x87_tag_word() == 0xffffu);
    BOOST_TEST(one + one == 2.0L);
  }
}

/// Compares batch and generic on one set: diagnostics equal, condition numbers and values
/// equal to round-off. Values: a sum of n terms of size V |w| |f| (or V |w'| |rho| |f| / h)
/// carries n eps of its magnitude per summation order, amplified by cond through the solve;
/// check_against() allows 8 n eps cond max|f| (divided by h for the gradient).
template <int Dim, typename S>
void compare(const std::string& scheme, const std::string& kernel_name, const mfv::ParticleSet<Dim, S>& set, S h,
             S cond_max = mfv::default_cond_max<S>()) {
  const auto kernel = mfv::Kernel::from_name(kernel_name);
  const mfv::BatchGrid<Dim, S> grid(set, S(kernel.support()) * h);
  const auto batch = mfv::evaluate_batch<Dim, S>(scheme, grid, set.field("f"), kernel, h, cond_max);
  check_x87_left_empty(scheme + " " + kernel_name + " " + std::to_string(Dim) + "D batch");
  const auto generic = mfv::evaluate(*mfv::make_scheme<Dim, S>(scheme), set, kernel, h, mfv::EvaluationRequest{}, cond_max);
  check_against(batch, generic, scheme + " " + kernel_name, h);
  if (scheme == "cspm") {  // the bench's instrument, cspm on packed neighbours (all targets)
    const S radius = S(kernel.support()) * h;
    std::vector<mfv::Index> all(set.size());
    for (std::size_t i = 0; i < all.size(); ++i) all[i] = static_cast<mfv::Index>(i);
    const auto lists = mfv::find_neighbors<Dim, S>(set.positions, radius);
    const auto packed = mfv::pack_neighbors<Dim, S>(set, lists, radius, all, set.field("f"));
    mfv::Evaluation<Dim, S> ev;
    mfv::evaluate_packed<Dim, S>(packed, kernel, h, cond_max, ev);
    check_x87_left_empty("cspm " + kernel_name + " " + std::to_string(Dim) + "D packed");
    check_against(ev, generic, "packed " + kernel_name, h);
  }
}

}  // namespace

BOOST_AUTO_TEST_CASE(profiles_match_the_kernel_module) {
  // The branch-free profiles of the batch evaluators, seen through shepard and sph on a
  // two-particle set at many distances: value sums V w and gradient sums V w'/q rho.
  for (const auto& kernel_name : mfv::Kernel::names())
    for (int k = 0; k <= 400; ++k) {
      const long double r = 3.2L * k / 400;
      mfv::ParticleSet<2, long double> set;
      set.positions = {mfv::Vec<2, long double>(0, 0), mfv::Vec<2, long double>(0.6L * r, 0.8L * r)};
      set.volumes = {1, 1};
      set.sides = {0, 0};
      set.set_field("f") = {1, 2};
      compare<2, long double>("sph", kernel_name, set, 1);
      compare<2, long double>("shepard", kernel_name, set, 1);
    }
}

BOOST_AUTO_TEST_CASE(batch_equals_generic_evaluate) {
  for (const auto& kernel : mfv::Kernel::names())
    for (const std::string scheme : {"sph", "shepard", "cspm"}) {
      compare<1, long double>(scheme, kernel, perturbed<1, long double>(60, 1), 1.3L / 60);
      compare<2, long double>(scheme, kernel, perturbed<2, long double>(18, 2), 1.3L / 18);
      compare<3, long double>(scheme, kernel, perturbed<3, long double>(8, 3), 1.3L / 8);
      compare<1, double>(scheme, kernel, perturbed<1, double>(60, 1), 1.3 / 60);
      compare<2, double>(scheme, kernel, perturbed<2, double>(18, 2), 1.3 / 18);
      compare<3, double>(scheme, kernel, perturbed<3, double>(8, 3), 1.3 / 8);
    }
}

BOOST_AUTO_TEST_CASE(ill_conditioned_particles) {
  // A cond_max between the condition numbers of the interior and of the boundary particles
  // (about 1.3-3 here): some particles of each group of batch_lanes are ill-conditioned and are
  // finished one at a time, the others in the lanes; statuses and values as evaluate()'s.
  for (const std::string scheme : {"sph", "shepard", "cspm"}) {
    compare<2, double>(scheme, "cubic", perturbed<2, double>(18, 11), 1.3 / 18, 1.5);
    compare<3, double>(scheme, "wendland-c2", perturbed<3, double>(8, 12), 1.3 / 8, 2.0);
  }
  const auto set = perturbed<2, double>(18, 11);
  const auto kernel = mfv::Kernel::from_name("cubic");
  const double h = 1.3 / 18;
  const mfv::BatchGrid<2, double> grid(set, 2 * h);
  const auto ev = mfv::evaluate_batch<2, double>("cspm", grid, set.field("f"), kernel, h, 1.5);
  std::size_t ill = 0;
  for (const auto& d : ev.diagnostics) ill += d.status == mfv::SolveStatus::ill_conditioned ? 1 : 0;
  BOOST_TEST(ill > ev.diagnostics.size() / 10);  // both kinds are present
  BOOST_TEST(ill < ev.diagnostics.size() * 9 / 10);
  // cond_max below 1: even sph's cond = 1 is ill-conditioned, everywhere, as in evaluate().
  for (const std::string scheme : {"sph", "shepard", "cspm"}) {
    const auto batch = mfv::evaluate_batch<2, double>(scheme, grid, set.field("f"), kernel, h, 0.5);
    const auto generic = mfv::evaluate(*mfv::make_scheme<2, double>(scheme), set, kernel, h, mfv::EvaluationRequest{}, 0.5);
    for (std::size_t t = 0; t < set.size(); ++t) {
      BOOST_TEST((batch.diagnostics[t].status == mfv::SolveStatus::ill_conditioned));
      BOOST_TEST((generic.diagnostics[t].status == mfv::SolveStatus::ill_conditioned));
      BOOST_TEST(std::isnan(batch.value(t, 0)));
    }
  }
}

BOOST_AUTO_TEST_CASE(outputs_that_overflow) {
  // Field values of +-1e308, the sign changing at x = 0.5: f_j - f_i overflows for the
  // particles near that line and is zero elsewhere (the candidates that are not neighbours
  // must not bring it in), and one NaN. A particle whose
  // output is not finite is singular with NaN values, as in evaluate(), also when the rest of its
  // group of batch_lanes is fine.
  auto set = perturbed<2, double>(14, 14);
  auto& f = set.set_field("f");
  for (std::size_t j = 0; j < f.size(); ++j) f[j] = (set.positions[j][0] < 0.5 ? -1.0 : 1.0) * 1e308;
  f[100] = std::numeric_limits<double>::quiet_NaN();  // poisons its neighbours only
  const auto kernel = mfv::Kernel::from_name("cubic");
  const double h = 1.3 / 14;
  const mfv::BatchGrid<2, double> grid(set, 2 * h);
  for (const std::string scheme : {"sph", "cspm"}) {
    const auto batch = mfv::evaluate_batch<2, double>(scheme, grid, f, kernel, h, 1e8);
    const auto generic = mfv::evaluate(*mfv::make_scheme<2, double>(scheme), set, kernel, h, mfv::EvaluationRequest{}, 1e8);
    std::size_t singular = 0;
    for (std::size_t t = 0; t < set.size(); ++t) {
      BOOST_TEST_CONTEXT(scheme << " particle " << t) {
        const bool bad = batch.diagnostics[t].status != mfv::SolveStatus::ok;
        singular += bad ? 1 : 0;
        for (std::size_t c = 0; c < batch.outputs.size(); ++c)
          BOOST_TEST((bad ? std::isnan(batch.value(t, c)) : std::isfinite(batch.value(t, c))));
        BOOST_TEST((batch.diagnostics[t].status == generic.diagnostics[t].status));
      }
    }
    BOOST_TEST(singular > 0);
    BOOST_TEST(singular < set.size());
  }
}

BOOST_AUTO_TEST_CASE(strips_narrower_than_the_radius) {
  // One column of cells: a row's window is the whole row, and the lanes of its last chunk run
  // past the row's end into the next row, whose particles are neighbours too (counted there):
  // those lanes must add nothing here.
  for (const std::string scheme : {"sph", "shepard", "cspm"}) {
    auto strip2 = mfv::lattice<2, double>({3, 40}, 0.025, mfv::Vec<2, double>::Zero());
    auto strip3 = mfv::lattice<3, double>({2, 2, 30}, 0.025, mfv::Vec<3, double>::Zero());
    mfv::perturb(strip2, 0.005, 9);
    mfv::perturb(strip3, 0.005, 10);
    for (auto* f : {&strip2.set_field("f"), &strip3.set_field("f")})
      for (std::size_t j = 0; j < f->size(); ++j) (*f)[j] = std::cos(0.1 * static_cast<double>(j));
    compare<2, double>(scheme, "cubic", strip2, 1.3 * 0.025);
    compare<3, double>(scheme, "quintic", strip3, 1.3 * 0.025);
  }
}

BOOST_AUTO_TEST_CASE(sparse_grids_and_singular_particles) {
  // Two clusters far apart (the sparse branch of the cell grid), and h so small in a third
  // cluster that its particles see no one (cspm singular there, as in evaluate()).
  auto a = perturbed<2, double>(10, 4);
  const auto b = perturbed<2, double>(10, 5);
  std::vector<double> f = a.field("f");
  for (std::size_t j = 0; j < b.size(); ++j) {
    a.add(b.positions[j] + mfv::Vec<2, double>(1e6, -3e5), b.volumes[j], b.sides[j]);
    f.push_back(b.field("f")[j]);
  }
  for (int k = 0; k < 5; ++k) {
    a.add(mfv::Vec<2, double>(-1e5 + 10.0 * k, 0), 0.01, 0);
    f.push_back(1);
  }
  a.set_field("f") = f;
  const auto kernel = mfv::Kernel::from_name("cubic");
  const mfv::BatchGrid<2, double> grid(a, 2 * 0.13);
  BOOST_TEST(!grid.cells().dense());
  compare<2, double>("cspm", "cubic", a, 0.13);
  const auto ev = mfv::evaluate_batch<2, double>("cspm", grid, a.field("f"), kernel, 0.13, mfv::default_cond_max<double>());
  for (std::size_t t = a.size() - 5; t < a.size(); ++t) {
    BOOST_TEST((ev.diagnostics[t].status == mfv::SolveStatus::singular));
    BOOST_TEST(std::isnan(ev.value(t, 1)));
  }
}

namespace {

/// Isolated pairs in 3D: each particle sees itself and one other, so its gradient matrix has
/// rank 1. Rounded, the closed-form (cofactor) inverse of a rank-1 3 x 3 matrix is all rounding
/// noise and its condition number can come out small (71 for one offset direction: cofactors
/// and determinant are noise of the same order). Two tests mark such a particle singular, as
/// evaluate() does: the neighbour count (< Dim) and the inverse's residual; either alone
/// suffices (without both, 238 of the 256 particles here fail).
template <typename S>
void check_isolated_pairs() {
  const S h = S(0.1);
  mfv::ParticleSet<3, S> set;
  std::vector<S> f;
  std::uint64_t state = 12345;
  const auto uniform = [&] {  // in (-1, 1)
    state = state * 6364136223846793005ULL + 1442695040888963407ULL;
    return S(2) * S(state >> 11) * S(0x1p-53) - S(1);
  };
  for (int k = 0; k < 64; ++k) {
    const mfv::Vec<3, S> c(S(10) * S(k), 0, 0);
    mfv::Vec<3, S> d(uniform(), uniform(), uniform());
    d *= S(1.5) * h / d.norm();
    set.add(c, S(0.01), 0);
    set.add(c + d, S(0.02), 0);
    f.push_back(1);
    f.push_back(uniform());
  }
  set.set_field("f") = f;
  const auto kernel = mfv::Kernel::from_name("cubic");
  const mfv::BatchGrid<3, S> grid(set, S(2) * h);
  const auto batch = mfv::evaluate_batch<3, S>("cspm", grid, set.field("f"), kernel, h, mfv::default_cond_max<S>());
  const auto generic =
      mfv::evaluate(*mfv::make_scheme<3, S>("cspm"), set, kernel, h, mfv::EvaluationRequest{}, mfv::default_cond_max<S>());
  for (std::size_t t = 0; t < set.size(); ++t) {
    BOOST_TEST_CONTEXT("particle " << t) {
      BOOST_TEST(batch.diagnostics[t].n_neighbors == 2);
      BOOST_TEST((generic.diagnostics[t].status == mfv::SolveStatus::singular));
      BOOST_TEST((batch.diagnostics[t].status == mfv::SolveStatus::singular));
      BOOST_TEST(std::isnan(batch.value(t, 1)));
    }
  }
}

/// A line of particles in 3D (every gradient matrix rank 1, with 3-5 neighbours each): before
/// the residual test the batch cspm reported these ok, cond 4e2-4e4, with a gradient of -69
/// for a field whose derivative is below 1.5. Singular in both engines, on the lanes' path and
/// the packed one; in 2D a line is caught by the condition number alone (checked too).
template <int Dim, typename S>
void check_line() {
  const S h = S(0.1);
  mfv::ParticleSet<Dim, S> set;
  std::vector<S> f;
  mfv::Vec<Dim, S> d;
  const S direction[3] = {S(0.02364325), S(0.90092739), S(-0.71168077)};
  for (int a = 0; a < Dim; ++a) d[a] = direction[a];
  d *= S(0.7) * h / d.norm();
  for (int k = 0; k < 40; ++k) {
    set.add(S(k) * d, S(0.01), 0);
    f.push_back(std::cos(S(k) * S(0.1)));
  }
  set.set_field("f") = f;
  const auto kernel = mfv::Kernel::from_name("cubic");
  const S radius = S(2) * h;
  const mfv::BatchGrid<Dim, S> grid(set, radius);
  const auto batch = mfv::evaluate_batch<Dim, S>("cspm", grid, set.field("f"), kernel, h, mfv::default_cond_max<S>());
  const auto generic =
      mfv::evaluate(*mfv::make_scheme<Dim, S>("cspm"), set, kernel, h, mfv::EvaluationRequest{}, mfv::default_cond_max<S>());
  std::vector<mfv::Index> all(set.size());
  for (std::size_t i = 0; i < all.size(); ++i) all[i] = static_cast<mfv::Index>(i);
  const auto packed = mfv::pack_neighbors<Dim, S>(set, mfv::find_neighbors<Dim, S>(set.positions, radius), radius, all,
                                                  set.field("f"));
  mfv::Evaluation<Dim, S> ev;
  mfv::evaluate_packed<Dim, S>(packed, kernel, h, mfv::default_cond_max<S>(), ev);
  for (std::size_t t = 0; t < set.size(); ++t) {
    BOOST_TEST_CONTEXT(Dim << "D particle " << t) {
      BOOST_TEST(batch.diagnostics[t].n_neighbors >= 3);
      BOOST_TEST((generic.diagnostics[t].status == mfv::SolveStatus::singular));
      BOOST_TEST((batch.diagnostics[t].status == mfv::SolveStatus::singular));
      BOOST_TEST((ev.diagnostics[t].status == mfv::SolveStatus::singular));
      BOOST_TEST(std::isnan(batch.value(t, 1)));
    }
  }
}

}  // namespace

BOOST_AUTO_TEST_CASE(isolated_pairs_in_3d) {
  check_isolated_pairs<double>();
  check_isolated_pairs<long double>();
}

BOOST_AUTO_TEST_CASE(particles_on_a_line) {
  check_line<3, double>();
  check_line<3, long double>();
  check_line<2, double>();
  check_line<2, long double>();
}

BOOST_AUTO_TEST_CASE(same_bits_for_any_thread_count) {
  const auto set = perturbed<2, double>(120, 6);
  const auto set_ld = perturbed<3, long double>(10, 7);
  const auto kernel = mfv::Kernel::from_name("cubic");
  const double h = 1.3 / 120;
  const mfv::BatchGrid<2, double> grid(set, 2 * h);
  const auto one = mfv::evaluate_batch<2, double>("cspm", grid, set.field("f"), kernel, h, 1e8, 1);
  const auto two = mfv::evaluate_batch<2, double>("cspm", grid, set.field("f"), kernel, h, 1e8, 2);
  const auto three = mfv::evaluate_batch<2, double>("cspm", grid, set.field("f"), kernel, h, 1e8, 3);
  BOOST_TEST(mfv::test::same_bits(one.values, two.values));
  BOOST_TEST(mfv::test::same_bits(one.values, three.values));
  const auto scheme = mfv::make_scheme<3, long double>("rdsph2");
  omp_set_num_threads(1);
  const auto g1 = mfv::evaluate(*scheme, set_ld, kernel, 1.3L / 10, mfv::EvaluationRequest{}, mfv::default_cond_max<long double>());
  omp_set_num_threads(2);
  const auto g2 = mfv::evaluate(*scheme, set_ld, kernel, 1.3L / 10, mfv::EvaluationRequest{}, mfv::default_cond_max<long double>());
  BOOST_TEST(mfv::test::same_bits(g1.values, g2.values));
  std::vector<long double> c1, c2;
  for (std::size_t t = 0; t < g1.diagnostics.size(); ++t) {
    c1.push_back(g1.diagnostics[t].cond);
    c2.push_back(g2.diagnostics[t].cond);
  }
  BOOST_TEST(mfv::test::same_bits(c1, c2));
}

namespace {

/// The batch cspm of `set` and of a shuffled copy (mfv::shuffle: new particle k is set's
/// perm[k]): the same bits at each particle, and the same diagnostics.
template <int Dim, typename S>
void check_numbering(const mfv::ParticleSet<Dim, S>& set, S h, const std::string& what) {
  auto shuffled = set;
  const auto perm = mfv::shuffle(shuffled, 2026);
  const auto& f = set.field("f");
  const auto& g = shuffled.field("f");
  const auto kernel = mfv::Kernel::from_name("cubic");
  const S radius = S(kernel.support()) * h;
  const auto a = mfv::evaluate_batch<Dim, S>("cspm", mfv::BatchGrid<Dim, S>(set, radius), f, kernel, h, S(1e8), 1);
  const auto b = mfv::evaluate_batch<Dim, S>("cspm", mfv::BatchGrid<Dim, S>(shuffled, radius), g, kernel, h, S(1e8), 1);
  const std::size_t n_out = a.outputs.size();
  std::vector<S> va, vb, ca, cb;
  int differ = 0;
  for (std::size_t k = 0; k < perm.size(); ++k) {
    for (std::size_t c = 0; c < n_out; ++c) {
      va.push_back(a.value(perm[k], c));
      vb.push_back(b.value(k, c));
    }
    const auto& da = a.diagnostics[perm[k]];
    const auto& db = b.diagnostics[k];
    ca.push_back(da.cond);
    cb.push_back(db.cond);
    differ += da.n_neighbors != db.n_neighbors || da.n_same_side != db.n_same_side || da.status != db.status ||
              da.n_unknowns != db.n_unknowns || da.n_used != db.n_used || da.fallback != db.fallback;
  }
  BOOST_TEST_CONTEXT(what) {
    BOOST_TEST(mfv::test::same_bits(va, vb));
    BOOST_TEST(mfv::test::same_bits(ca, cb));
    BOOST_TEST(differ == 0);
  }
}

}  // namespace

BOOST_AUTO_TEST_CASE(the_numbering_does_not_change_the_bits) {
  // The batch finishes a block of targets straight into the outputs where the particles'
  // numbers lie close together (the generator's numbering here) and through a buffer copied
  // afterwards where they do not (the shuffled copy: spans of ~n > 8 * 2048): both give the
  // same bits. The grid's order of the particles, and with it every sum's order, is the same
  // under any numbering: by position, ties in x (the exact lattices, where every cell has them)
  // broken by y and z, not by the particles' numbers.
  check_numbering<2, double>(perturbed<2, double>(200, 11), 1.3 / 200, "2D double");
  check_numbering<2, long double>(perturbed<2, long double>(200, 12), 1.3L / 200, "2D long double");
  check_numbering<3, double>(perturbed<3, double>(30, 13), 1.3 / 30, "3D double");
  // Exact lattices (amplitude 0): every cell has ties in x, which the grid breaks by y and z
  // (broken by index, they made the values depend on the numbering).
  check_numbering<2, double>(perturbed<2, double>(200, 0, 0), 1.3 / 200, "2D double, exact lattice");
  check_numbering<2, long double>(perturbed<2, long double>(200, 0, 0), 1.3L / 200, "2D long double, exact lattice");
  check_numbering<3, double>(perturbed<3, double>(30, 0, 0), 1.3 / 30, "3D double, exact lattice");
}

BOOST_AUTO_TEST_CASE(refusals) {
  const auto set = perturbed<2, double>(8, 8);
  const auto kernel = mfv::Kernel::from_name("cubic");
  const mfv::BatchGrid<2, double> grid(set, 0.5);
  const auto& f = set.field("f");
  const std::vector<double> short_field(3);
  const auto run = [&](const char* scheme, const std::vector<double>& field, double h) {
    return mfv::evaluate_batch<2, double>(scheme, grid, field, kernel, h, 1e8);
  };
  BOOST_CHECK_THROW(run("rsph1", f, 0.25), mfv::InputError);
  BOOST_CHECK_THROW(run("cspm", f, 0.3), mfv::InputError);
  BOOST_CHECK_THROW(run("cspm", short_field, 0.25), mfv::InputError);
  const auto lists = mfv::find_neighbors<2, double>(set.positions, 0.5);
  const std::vector<mfv::Index> targets{0, 5}, outside{0, 64};
  const auto pack = [&](const mfv::NeighborLists& l, const std::vector<mfv::Index>& t, const std::vector<double>& field) {
    return mfv::pack_neighbors<2, double>(set, l, 0.5, t, field);
  };
  BOOST_CHECK_THROW(pack(lists, outside, f), mfv::InputError);
  BOOST_CHECK_THROW(pack(lists, targets, short_field), mfv::InputError);
  BOOST_CHECK_THROW(pack(mfv::NeighborLists{}, targets, f), mfv::InputError);
  const auto packed = pack(lists, targets, f);
  BOOST_TEST(packed.offsets.back() % mfv::batch_lanes<double> == 0);  // padded to the double lanes
  mfv::Evaluation<2, double> ev;
  const auto evaluate = [&](double h) { mfv::evaluate_packed<2, double>(packed, kernel, h, 1e8, ev); };
  BOOST_CHECK_THROW(evaluate(0.3), mfv::InputError);
  evaluate(0.25);
  BOOST_TEST(ev.targets == targets);
}
