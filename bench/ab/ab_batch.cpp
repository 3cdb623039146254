// The driver of bench/ab/ab_batch.sh (which see): two versions of the batch engine, compiled
// into mfv::va and mfv::vb, timed on the same particles in alternating rounds.
#include "batch_a.hpp"
#include "batch_b.hpp"
#include "mfv/particles/generators.hpp"
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <omp.h>
using namespace mfv;
static double now() { return std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch()).count(); }
template <int Dim, typename G, typename Fn>
void time_one(G& grid, const ParticleSet<Dim, double>& p, double radius, Fn eval, int reps, double& tg, double& te) {
  for (int r = 0; r < reps; ++r) {
    double t0 = now(); grid.rebuild(p, radius); double t1 = now(); eval(); double t2 = now();
    tg = std::min(tg, t1 - t0); te = std::min(te, t2 - t1);
  }
}
template <int Dim, typename S> unsigned long long hash(const Evaluation<Dim, S>& ev) {
  unsigned long long h = 1469598103934665603ull;
  for (std::size_t i = 0; i < ev.targets.size(); ++i) for (std::size_t c = 0; c < ev.outputs.size(); ++c) { double v = double(ev.value(i, c)); unsigned long long u; std::memcpy(&u, &v, 8); h = (h ^ u) * 1099511628211ull; }
  return h;
}
template <int Dim> void go(int rounds, int reps) {
  const bool xmajor = getenv("XMAJOR") && atoi(getenv("XMAJOR"));
  const bool perturb_ = getenv("PERTURB") && atoi(getenv("PERTURB"));
  const char* scheme = getenv("SCHEME") ? getenv("SCHEME") : "cspm";
  const int n = getenv("N") ? atoi(getenv("N")) : (Dim == 2 ? 1000 : 100);
  const double dx = 1.0 / n;
  std::array<int, Dim> counts; counts.fill(n);
  auto p = lattice<Dim, double>(counts, dx, Vec<Dim, double>::Zero());
  if (perturb_) perturb(p, 0.1 * dx, 1);
  if (xmajor && Dim == 2) { auto q = p; for (int i = 0; i < n; ++i) for (int j = 0; j < n; ++j) q.positions[i * n + j] = p.positions[j * n + i]; p = q; }
  auto& f = p.set_field("f");
  for (std::size_t j = 0; j < p.size(); ++j) { const auto& x = p.positions[j]; f[j] = std::sin(2 * x[0] + 0.3) * std::cos(1.5 * x[Dim - 1]); }
  const Kernel kernel = Kernel::from_name("cubic");
  const double h = 1.3 * dx, radius = kernel.support() * h;
  va::BatchGrid<Dim, double> ga(p, radius); vb::BatchGrid<Dim, double> gb(p, radius);
  // The two outputs trade places every round (the versions' grids cannot: their types differ),
  // so that neither version keeps the better-placed pages of the outputs for the whole run.
  Evaluation<Dim, double> e0, e1;
  Evaluation<Dim, double>*out_a = &e0, *out_b = &e1;
  const auto& fld = p.field("f");
  auto eval_a = [&] { va::evaluate_batch<Dim, double>(scheme, ga, fld, kernel, h, 1e12, *out_a, 1); };
  auto eval_b = [&] { vb::evaluate_batch<Dim, double>(scheme, gb, fld, kernel, h, 1e12, *out_b, 1); };
  eval_a(); eval_b();
  std::vector<double> ra, rb;
  double tga = 1e9, tea = 1e9, tgb = 1e9, teb = 1e9;
  for (int r = 0; r < rounds; ++r) {
    std::swap(out_a, out_b);
    double g1 = 1e9, e1 = 1e9, g2 = 1e9, e2 = 1e9;
    time_one<Dim>(ga, p, radius, eval_a, reps, g1, e1);
    time_one<Dim>(gb, p, radius, eval_b, reps, g2, e2);
    ra.push_back(e2 / e1);
    tga = std::min(tga, g1); tea = std::min(tea, e1); tgb = std::min(tgb, g2); teb = std::min(teb, e2);
    rb.push_back(g2 / g1);
  }
  std::sort(ra.begin(), ra.end()); std::sort(rb.begin(), rb.end());
  const double np = double(p.size());
  std::printf("%dD %s n=%zu: A grid %.2f eval %.2f ns/p | B grid %.2f eval %.2f ns/p | B/A eval: median %.4f [q1 %.4f q3 %.4f] grid median %.4f | hash A %016llx B %016llx\n",
              Dim, scheme, p.size(), tga * 1e9 / np, tea * 1e9 / np, tgb * 1e9 / np, teb * 1e9 / np, ra[ra.size() / 2], ra[ra.size() / 4],
              ra[3 * ra.size() / 4], rb[rb.size() / 2], hash(*out_a), hash(*out_b));
}
int main(int argc, char** argv) {
  omp_set_num_threads(1);
  int rounds = argc > 1 ? atoi(argv[1]) : 20, reps = argc > 2 ? atoi(argv[2]) : 3;
  int dim = getenv("DIM") ? atoi(getenv("DIM")) : 2;
  if (dim == 2) go<2>(rounds, reps); else go<3>(rounds, reps);
}
