// blocked_product: every entry is the dot product summed in ascending index from zero, bit for bit,
// for every shape (odd and even row counts on both sides, empty and short sums), in double and in
// long double. The moment matrix M = P m^T, the effective weights M^-1 P and the reproduction
// check's estimates are computed by it and rely on this order: their bits must not depend on the
// 2 x 2 blocking, nor on which other entries are computed.
#define BOOST_TEST_MODULE core
#include "test_support.hpp"

#include <random>
#include <vector>

#include "mfv/core/blocked_product.hpp"

namespace {

template <typename S>
void check_every_shape() {
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> u(-1, 1);
  const auto value = [&] { return static_cast<S>(u(rng)) + static_cast<S>(u(rng)) * S(1e-9); };  // all 64 bits used
  std::size_t mismatched = 0, written_twice = 0, missing = 0, out_of_range = 0;
  for (std::size_t n_p = 1; n_p <= 5; ++n_p)
    for (std::size_t n_m = 1; n_m <= 5; ++n_m)
      for (std::size_t nu = 0; nu <= 9; ++nu) {
        std::vector<S> p(n_p * nu), m(n_m * nu);
        for (auto& x : p) x = value();
        for (auto& x : m) x = value();
        std::vector<S> got(n_p * n_m, S(0));
        std::vector<int> hits(n_p * n_m, 0);
        mfv::blocked_product(p.data(), m.data(), n_p, n_m, nu, [&](std::size_t t, std::size_t a, S c) {
          if (t >= n_p || a >= n_m) {
            ++out_of_range;
            return;
          }
          got[t * n_m + a] = c;
          ++hits[t * n_m + a];
        });
        for (std::size_t t = 0; t < n_p; ++t)
          for (std::size_t a = 0; a < n_m; ++a) {
            S want = 0;
            for (std::size_t k = 0; k < nu; ++k) want += p[t * nu + k] * m[a * nu + k];
            if (hits[t * n_m + a] == 0) ++missing;
            if (hits[t * n_m + a] > 1) ++written_twice;
            if (!mfv::test::same_value_bits(want, got[t * n_m + a])) {
              ++mismatched;
              BOOST_TEST_MESSAGE("n_p " << n_p << " n_m " << n_m << " nu " << nu << " entry (" << t << ", " << a << ")");
            }
          }
      }
  BOOST_TEST(out_of_range == 0u);
  BOOST_TEST(missing == 0u);
  BOOST_TEST(written_twice == 0u);
  BOOST_TEST(mismatched == 0u);
}

}  // namespace

BOOST_AUTO_TEST_CASE(ascending_sums_in_double) { check_every_shape<double>(); }

BOOST_AUTO_TEST_CASE(ascending_sums_in_long_double) { check_every_shape<long double>(); }
