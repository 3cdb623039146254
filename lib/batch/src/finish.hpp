// The finish of the batch loops (FinishQueue): particles' totals solved batch_lanes at a time
// and concluded into outputs and diagnostics.
// An internal header of the batch module (lib/batch/src): its definitions have internal linkage
// (an unnamed namespace), as when the module was one translation unit, so that each translation
// unit that includes it compiles and inlines its own copy.
#pragma once

#include "simd.hpp"
#include "solve.hpp"
#include "sums.hpp"

#include "mfv/batch/lanes.hpp"
#include "mfv/schemes/scheme.hpp"

#include <cstddef>
#include <limits>

namespace mfv {

namespace {

/// Finishes particles from their totals, batch_lanes<E> at a time: consecutive targets are
/// queued, and a full queue (or the rest, at flush()) is solved in the lanes with solve(),
/// then each particle concluded. Which particles share the lanes depends only on the input
/// (consecutive targets of one row or block), never on the thread count; the lanes do not
/// interact, so a particle's bits do not depend on its neighbours in the queue either.
template <Kind K, int Dim, typename E>
class FinishQueue {
  static constexpr int L = batch_lanes<E>;
  using S = std::conditional_t<(L > 1), VD, E>;

 public:
  FinishQueue(E w_scale, E h, E cond_max, std::size_t n_out)
      : w_scale_(w_scale), h_(h), cond_max_(cond_max), n_out_(n_out) {}
  /// Queues a particle's sums (S: its vector lanes in double, the scalar sums in long double).
  void push(const Sums<Dim, S>& acc, E* out, Diagnostics<E>* diag) {
    acc_[n_] = acc;
    out_[n_] = out;
    diag_[n_] = diag;
    if (++n_ == L) run();
  }
  void flush() {
    if (n_ > 0) run();
  }

 private:
  // Out of line: inlined into the row loop, it makes GCC compile the candidate loop worse
  // (docs/performance.md).
  [[gnu::noinline]] void run() {
    Moments<Dim, S> m;
    S count;
    if constexpr (L == 1) {
      const Sums<Dim, S>& a = acc_[0];  // the scalar loops sum in rho already
      m.s0 = a.s0;
      m.s1 = a.s1;
      for (int c = 0; c < Dim; ++c) m.g[c] = a.g[c];
      for (int e = 0; e < n_sym<Dim>; ++e) m.b[e] = a.b[e];
      count = E(a.icount);
    } else {
      const E inv_h = E(1) / h_;
      const auto sum = [&](auto member) { return reduce_lanes(n_, [&](int p) -> const VD& { return member(acc_[p]); }); };
      m.s0 = sum([](const Sums<Dim, S>& a) -> const VD& { return a.s0; });
      m.s1 = sum([](const Sums<Dim, S>& a) -> const VD& { return a.s1; });
      // The vector lanes sum in x_j - x_i: rescaled to rho here.
      for (int c = 0; c < Dim; ++c) m.g[c] = sum([c](const Sums<Dim, S>& a) -> const VD& { return a.g[c]; }) * inv_h;
      for (int e = 0; e < n_sym<Dim>; ++e)
        m.b[e] = sum([e](const Sums<Dim, S>& a) -> const VD& { return a.b[e]; }) * (inv_h * inv_h);
      count = S([&](int l) { return E(acc_[l < n_ ? l : 0].icount); });
    }
    conclude(solve<K, Dim>(m, count, w_scale_, h_));
    n_ = 0;
  }

  /// Each queued particle's status, outputs (NaN unless ok) and diagnostics: the statuses of
  /// classify() (singular, ill-conditioned above cond_max, ok), then singular for an ok particle
  /// with a non-finite output, decided for all lanes at once as selects and stored once per
  /// vector (faster than deciding lane by lane); with one lane (long double) S is the scalar.
  /// tests/batch/test_batch.cpp checks every status and value against evaluate().
  void conclude(const Solved<Dim, S>& r) {
    using M = Mask<S>;
    constexpr E nan = std::numeric_limits<E>::quiet_NaN();
    M finite(true);
    for (std::size_t c = 0; c < n_out_; ++c) finite = finite && visfinite(r.out[c]);
    const M singular = r.singular || !visfinite(r.cond);
    const M ill = !singular && (r.cond > S(cond_max_));
    const M ok = !singular && !ill && finite;
    alignas(64) E value[1 + Dim][L], cond[L], status[L];
    for (std::size_t c = 0; c < n_out_; ++c) store_lanes(pick(ok, r.out[c], S(nan)), value[c]);
    store_lanes(r.cond, cond);
    store_lanes(pick(ok, S(E(SolveStatus::ok)), pick(ill, S(E(SolveStatus::ill_conditioned)), S(E(SolveStatus::singular)))),
                status);
    for (int l = 0; l < n_; ++l) {
      for (std::size_t c = 0; c < n_out_; ++c) out_[l][c] = value[c][l];
      Diagnostics<E>& d = *diag_[l];
      d.n_neighbors = acc_[l].icount;
      d.n_same_side = acc_[l].isame;
      d.cond = cond[l];
      d.status = static_cast<SolveStatus>(static_cast<int>(status[l]));
      d.n_unknowns = K == Kind::sph ? 0 : K == Kind::cspm ? Dim : 1;
      d.n_used = K == Kind::sph ? 0 : acc_[l].icount;
      d.fallback = 0;
    }
  }

  Sums<Dim, S> acc_[L];
  E* out_[L] = {};
  Diagnostics<E>* diag_[L] = {};
  int n_ = 0;
  E w_scale_, h_, cond_max_;
  std::size_t n_out_;
};

}  // namespace

}  // namespace mfv
