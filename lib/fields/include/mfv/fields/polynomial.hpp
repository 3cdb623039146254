// Analytic test fields with exact derivatives: polynomials (with, optionally, sin, cos and exp
// factors of one variable each: smooth non-polynomial fields for convergence studies), and
// piecewise fields that take a different one on each side label (a jump across an interface).
#pragma once

#include "mfv/core/multi_index.hpp"
#include "mfv/core/output.hpp"
#include "mfv/particles/particle_set.hpp"

#include <map>
#include <string>
#include <string_view>
#include <vector>

namespace mfv {

/// p(x) = sum_t c_t x^(e_t) prod_f g_f(x), with g_f one of sin(k x_a + phi), cos(k x_a + phi),
/// exp(k x_a + phi). Exact derivatives of any order (Leibniz per variable).
template <int Dim, typename Scalar>
class Polynomial {
 public:
  struct Factor {
    enum class Kind { sin, cos, exp } kind = Kind::sin;
    int axis = 0;
    Scalar k = 1, phase = 0;
  };
  struct Term {
    MultiIndex<Dim> exponent{};
    Scalar coefficient{};
    std::vector<Factor> factors{};
  };
  /// degree() of a field with sin/cos/exp factors: no polynomial degree covers it.
  static constexpr int not_a_polynomial = 1000;

  Polynomial() = default;
  explicit Polynomial(std::vector<Term> terms) : terms_(std::move(terms)) {}
  /// The monomial x^e.
  static Polynomial monomial(const MultiIndex<Dim>& e, Scalar c = Scalar(1));

  /// Parses "3*x^2*y - 2.5*x + 1 + sin(2*x + 0.5)*exp(-y)" (variables x, y, z as the dimension
  /// allows; '^' with a non-negative integer exponent; '*' between factors; sin, cos, exp of
  /// k*v + c for one variable v; numbers at full precision). Throws InputError with the
  /// offending position.
  static Polynomial parse(std::string_view text);

  /// D^a p(x), the exact partial derivative (a = 0: the value).
  Scalar derivative(const MultiIndex<Dim>& a, const Vec<Dim, Scalar>& x) const;
  Scalar value(const Vec<Dim, Scalar>& x) const { return derivative(MultiIndex<Dim>{}, x); }
  /// Total degree (-1 for the zero polynomial; not_a_polynomial with sin/cos/exp factors).
  int degree() const;
  const std::vector<Term>& terms() const { return terms_; }
  Polynomial operator+(const Polynomial& other) const;
  /// Text in the syntax parse() reads.
  std::string to_string() const;

 private:
  std::vector<Term> terms_;
};

/// A field given by one polynomial per side label.
template <int Dim, typename Scalar>
class PiecewisePolynomial {
 public:
  PiecewisePolynomial() = default;
  /// The same polynomial on every side.
  explicit PiecewisePolynomial(Polynomial<Dim, Scalar> everywhere) : default_(std::move(everywhere)), has_default_(true) {}
  /// Sets the polynomial used on side s.
  PiecewisePolynomial& on_side(int s, Polynomial<Dim, Scalar> p);

  /// D^a f at x for a particle on side s. Throws InputError if no polynomial covers side s.
  Scalar derivative(const MultiIndex<Dim>& a, const Vec<Dim, Scalar>& x, int s) const;
  /// The exact counterpart of an output (sum_t c_t D^{a_t} f) at x on side s.
  Scalar exact(const Output<Dim>& o, const Vec<Dim, Scalar>& x, int s) const {
    return o.exact([&](const MultiIndex<Dim>& a) { return derivative(a, x, s); });
  }
  const Polynomial<Dim, Scalar>& on(int s) const;
  int degree() const;

 private:
  std::map<int, Polynomial<Dim, Scalar>> pieces_;
  Polynomial<Dim, Scalar> default_;
  bool has_default_ = false;
};

/// Writes field column `name` = f at every particle and, if with_gradient, the exact gradient
/// into name_x [, name_y [, name_z]] (the DSPH prior-gradient columns).
template <int Dim, typename Scalar>
void sample_field(ParticleSet<Dim, Scalar>& particles, const std::string& name,
                  const PiecewisePolynomial<Dim, Scalar>& f, bool with_gradient);

/// The test functions of Yan & Xu (2015), by equation number: "eq13", "eq15", "eq29" (linear),
/// "eq30" (quadratic), "eq31" (cubic), "eq32" (x^2), all 1D, side 0 = left of the interface,
/// side 1 = right; "eq33" (2D, side 1 = x >= 0). The left-hand forms of eq. 29-31 are x, x, x^3
/// (docs/seed.md).
template <int Dim, typename Scalar>
PiecewisePolynomial<Dim, Scalar> seed_function(std::string_view equation);

/// Names accepted by seed_function for this dimension.
template <int Dim>
std::vector<std::string> seed_function_names();

}  // namespace mfv
