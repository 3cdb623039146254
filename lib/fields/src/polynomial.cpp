#include "mfv/fields/polynomial.hpp"

#include "mfv/core/error.hpp"
#include "mfv/core/format.hpp"

#include <cctype>
#include <cmath>

namespace mfv {

template <int Dim, typename Scalar>
Polynomial<Dim, Scalar> Polynomial<Dim, Scalar>::monomial(const MultiIndex<Dim>& e, Scalar c) {
  return Polynomial({Term{e, c}});
}

namespace {

/// Derivatives 0..m of one univariate factor at x.
template <typename Scalar, typename Factor>
std::vector<Scalar> factor_derivatives(const Factor& f, Scalar x, int m) {
  std::vector<Scalar> d(static_cast<std::size_t>(m + 1));
  const Scalar arg = f.k * x + f.phase;
  const Scalar half_pi = std::acos(Scalar(-1)) / 2;
  Scalar kj = 1;
  for (int j = 0; j <= m; ++j, kj *= f.k) {
    using K = typename Factor::Kind;
    if (f.kind == K::sin) d[static_cast<std::size_t>(j)] = kj * std::sin(arg + j * half_pi);
    else if (f.kind == K::cos) d[static_cast<std::size_t>(j)] = kj * std::cos(arg + j * half_pi);
    else d[static_cast<std::size_t>(j)] = kj * std::exp(arg);
  }
  return d;
}

/// Leibniz: derivatives 0..m of u v from those of u and v.
template <typename Scalar>
std::vector<Scalar> product_derivatives(const std::vector<Scalar>& u, const std::vector<Scalar>& v) {
  const std::size_t m = u.size() - 1;
  std::vector<Scalar> out(m + 1, Scalar(0));
  for (std::size_t n = 0; n <= m; ++n) {
    Scalar binom = 1;
    for (std::size_t j = 0; j <= n; ++j) {
      out[n] += binom * u[j] * v[n - j];
      binom = binom * static_cast<Scalar>(n - j) / static_cast<Scalar>(j + 1);
    }
  }
  return out;
}

}  // namespace

template <int Dim, typename Scalar>
Scalar Polynomial<Dim, Scalar>::derivative(const MultiIndex<Dim>& a, const Vec<Dim, Scalar>& x) const {
  Scalar sum = 0;
  for (const auto& t : terms_) {
    Scalar v = t.coefficient;
    for (int c = 0; c < Dim && v != Scalar(0); ++c) {
      const int e = t.exponent[static_cast<std::size_t>(c)], d = a[static_cast<std::size_t>(c)];
      // The monomial x_c^e: derivatives 0..d.
      std::vector<Scalar> u(static_cast<std::size_t>(d + 1), Scalar(0));
      for (int j = 0; j <= std::min(d, e); ++j) {
        Scalar w = 1;
        for (int k = 0; k < j; ++k) w *= static_cast<Scalar>(e - k);  // falling factorial
        for (int k = 0; k < e - j; ++k) w *= x[c];
        u[static_cast<std::size_t>(j)] = w;
      }
      for (const auto& f : t.factors)
        if (f.axis == c) u = product_derivatives(u, factor_derivatives<Scalar>(f, x[c], d));
      v *= u[static_cast<std::size_t>(d)];
    }
    sum += v;
  }
  return sum;
}

template <int Dim, typename Scalar>
int Polynomial<Dim, Scalar>::degree() const {
  int d = -1;
  for (const auto& t : terms_) {
    if (t.coefficient == Scalar(0)) continue;
    if (!t.factors.empty()) return not_a_polynomial;
    d = std::max(d, mfv::degree<Dim>(t.exponent));
  }
  return d;
}

template <int Dim, typename Scalar>
Polynomial<Dim, Scalar> Polynomial<Dim, Scalar>::operator+(const Polynomial& other) const {
  auto terms = terms_;
  terms.insert(terms.end(), other.terms_.begin(), other.terms_.end());
  return Polynomial(std::move(terms));
}

template <int Dim, typename Scalar>
std::string Polynomial<Dim, Scalar>::to_string() const {
  if (terms_.empty()) return "0";
  std::string out;
  constexpr char axes[3] = {'x', 'y', 'z'};
  for (const auto& t : terms_) {
    const bool negative = t.coefficient < Scalar(0);
    if (!out.empty()) out += negative ? " - " : " + ";
    else if (negative) out += "-";
    out += format_roundtrip(negative ? -t.coefficient : t.coefficient);
    for (int c = 0; c < Dim; ++c) {
      const int e = t.exponent[static_cast<std::size_t>(c)];
      if (e == 0) continue;
      out += std::string("*") + axes[c];
      if (e > 1) out += "^" + std::to_string(e);
    }
    for (const auto& f : t.factors) {
      const char* fn = f.kind == Factor::Kind::sin ? "sin" : f.kind == Factor::Kind::cos ? "cos" : "exp";
      out += std::string("*") + fn + "(" + format_roundtrip(f.k) + "*" + axes[f.axis] +
             (f.phase < 0 ? " - " + format_roundtrip(-f.phase) : " + " + format_roundtrip(f.phase)) + ")";
    }
  }
  return out;
}

namespace {

/// The reader behind Polynomial::parse(): the text and a position in it. Each read step consumes
/// what it reads (and the blanks after it where it says so) and throws InputError naming the
/// text and the 1-based position at which it failed.
template <int Dim, typename Scalar>
class PolynomialReader {
 public:
  using Term = typename Polynomial<Dim, Scalar>::Term;
  using Factor = typename Polynomial<Dim, Scalar>::Factor;

  explicit PolynomialReader(std::string_view text) : text_(text) {}

  /// The whole text: [sign] term, then (+|-) term, ... to the end; at least one term.
  std::vector<Term> read_terms() {
    std::vector<Term> terms;
    skip();
    if (pos_ == text_.size()) throw fail("empty expression");
    bool first = true;
    while (true) {
      terms.push_back(read_term(first));
      first = false;
      skip();
      if (pos_ == text_.size()) break;
    }
    return terms;
  }

 private:
  InputError fail(const std::string& what) const {
    return InputError("polynomial '" + std::string(text_) + "': " + what + " at character " + std::to_string(pos_ + 1));
  }
  void skip() {
    while (pos_ < text_.size() && (text_[pos_] == ' ' || text_[pos_] == '\t')) ++pos_;
  }
  static bool is_number_char(char c) {
    return std::isdigit(static_cast<unsigned char>(c)) || c == '.' || c == 'e' || c == 'E';
  }
  bool at_digit() const {
    return pos_ < text_.size() && (std::isdigit(static_cast<unsigned char>(text_[pos_])) || text_[pos_] == '.');
  }

  /// One term: its sign (optional on the first term, required on the others), then factors
  /// joined by '*'.
  Term read_term(bool first) {
    skip();
    Scalar sign = 1;
    if (pos_ < text_.size() && (text_[pos_] == '+' || text_[pos_] == '-')) {
      if (text_[pos_] == '-') sign = -1;
      ++pos_;
      skip();
    } else if (!first) {
      throw fail("expected '+' or '-'");
    }
    Term term{MultiIndex<Dim>{}, sign};
    bool need_factor = true;
    while (need_factor) {
      read_factor(term);
      skip();
      need_factor = pos_ < text_.size() && text_[pos_] == '*';
      if (need_factor) ++pos_;
    }
    return term;
  }

  /// One factor into the term: a number (multiplies the coefficient), sin/cos/exp(...) (a
  /// factor) or a variable with an optional power (adds to its exponent).
  void read_factor(Term& term) {
    skip();
    if (pos_ >= text_.size()) throw fail("expected a number or a variable");
    const char c = text_[pos_];
    if (std::isdigit(static_cast<unsigned char>(c)) || c == '.') {
      term.coefficient *= read_coefficient();
    } else if (text_.substr(pos_, 4) == "sin(" || text_.substr(pos_, 4) == "cos(" || text_.substr(pos_, 4) == "exp(") {
      term.factors.push_back(read_function());
    } else if (c == 'x' || c == 'y' || c == 'z') {
      const int axis = c - 'x';
      if (axis >= Dim) throw fail(std::string("variable '") + c + "' in a " + std::to_string(Dim) + "D field");
      ++pos_;
      term.exponent[static_cast<std::size_t>(axis)] += read_power();
    } else {
      throw fail(std::string("unexpected '") + c + "'");
    }
  }

  /// A number, with a signed exponent part (1e-3, 2.5E+4), at full precision.
  Scalar read_coefficient() {
    std::size_t end = pos_;
    while (end < text_.size() &&
           (is_number_char(text_[end]) ||
            ((text_[end] == '+' || text_[end] == '-') && (text_[end - 1] == 'e' || text_[end - 1] == 'E'))))
      ++end;
    const auto v = parse_number<Scalar>(text_.substr(pos_, end - pos_));
    if (!v) throw fail("invalid number '" + std::string(text_.substr(pos_, end - pos_)) + "'");
    pos_ = end;
    return *v;
  }

  /// sin(, cos( or exp( then, inside, [sign][number [*]] variable [(+|-) number] and ')'.
  Factor read_function() {
    Factor f;
    f.kind = text_.substr(pos_, 3) == "sin" ? Factor::Kind::sin : text_.substr(pos_, 3) == "cos" ? Factor::Kind::cos : Factor::Kind::exp;
    pos_ += 4;
    skip();
    Scalar ksign = 1;
    if (pos_ < text_.size() && (text_[pos_] == '-' || text_[pos_] == '+')) {
      if (text_[pos_] == '-') ksign = -1;
      ++pos_;
      skip();
    }
    Scalar k = 1;
    if (at_digit()) {
      std::size_t end = pos_;
      while (end < text_.size() && is_number_char(text_[end])) ++end;
      const auto v = parse_number<Scalar>(text_.substr(pos_, end - pos_));
      if (!v) throw fail("invalid number '" + std::string(text_.substr(pos_, end - pos_)) + "'");
      k = *v;
      pos_ = end;
      skip();
      if (pos_ < text_.size() && text_[pos_] == '*') ++pos_;
      skip();
    }
    if (pos_ >= text_.size() || text_[pos_] < 'x' || text_[pos_] > 'z') throw fail("expected k*x + c inside the function");
    f.axis = text_[pos_] - 'x';
    if (f.axis >= Dim) throw fail(std::string("variable '") + text_[pos_] + "' in a " + std::to_string(Dim) + "D field");
    f.k = ksign * k;
    ++pos_;
    skip();
    if (pos_ < text_.size() && (text_[pos_] == '+' || text_[pos_] == '-')) {
      const Scalar psign = text_[pos_] == '-' ? -1 : 1;
      ++pos_;
      skip();
      std::size_t end = pos_;
      while (end < text_.size() && is_number_char(text_[end])) ++end;
      const auto v = parse_number<Scalar>(text_.substr(pos_, end - pos_));
      if (!v) throw fail("expected a number after '+' or '-' inside the function");
      f.phase = psign * *v;
      pos_ = end;
      skip();
    }
    if (pos_ >= text_.size() || text_[pos_] != ')') throw fail("expected ')'");
    ++pos_;
    return f;
  }

  /// After a variable: '^' and an exponent in 0..64, or 1 without '^'.
  int read_power() {
    int e = 1;
    skip();
    if (pos_ < text_.size() && text_[pos_] == '^') {
      ++pos_;
      skip();
      std::size_t end = pos_;
      while (end < text_.size() && std::isdigit(static_cast<unsigned char>(text_[end]))) ++end;
      const auto v = parse_integer(text_.substr(pos_, end - pos_));
      if (!v || *v > 64) throw fail("expected an exponent between 0 and 64");
      e = static_cast<int>(*v);
      pos_ = end;
    }
    return e;
  }

  std::string_view text_;
  std::size_t pos_ = 0;
};

}  // namespace

template <int Dim, typename Scalar>
Polynomial<Dim, Scalar> Polynomial<Dim, Scalar>::parse(std::string_view text) {
  return Polynomial(PolynomialReader<Dim, Scalar>(text).read_terms());
}

template <int Dim, typename Scalar>
PiecewisePolynomial<Dim, Scalar>& PiecewisePolynomial<Dim, Scalar>::on_side(int s, Polynomial<Dim, Scalar> p) {
  pieces_[s] = std::move(p);
  return *this;
}

template <int Dim, typename Scalar>
const Polynomial<Dim, Scalar>& PiecewisePolynomial<Dim, Scalar>::on(int s) const {
  if (const auto it = pieces_.find(s); it != pieces_.end()) return it->second;
  if (has_default_) return default_;
  throw InputError("field has no polynomial for side " + std::to_string(s));
}

template <int Dim, typename Scalar>
Scalar PiecewisePolynomial<Dim, Scalar>::derivative(const MultiIndex<Dim>& a, const Vec<Dim, Scalar>& x,
                                                    int s) const {
  return on(s).derivative(a, x);
}

template <int Dim, typename Scalar>
int PiecewisePolynomial<Dim, Scalar>::degree() const {
  int d = has_default_ ? default_.degree() : -1;
  for (const auto& [s, p] : pieces_) d = std::max(d, p.degree());
  return d;
}

template <int Dim, typename Scalar>
void sample_field(ParticleSet<Dim, Scalar>& particles, const std::string& name,
                  const PiecewisePolynomial<Dim, Scalar>& f, bool with_gradient) {
  auto& column = particles.set_field(name);
  for (std::size_t j = 0; j < particles.size(); ++j)
    column[j] = f.derivative(MultiIndex<Dim>{}, particles.positions[j], particles.sides[j]);
  if (!with_gradient) return;
  const auto names = prior_gradient_columns<Dim>(name);
  for (int a = 0; a < Dim; ++a) {
    const MultiIndex<Dim> e = axis_index<Dim>(a, 1);
    auto& g = particles.set_field(names[static_cast<std::size_t>(a)]);
    for (std::size_t j = 0; j < particles.size(); ++j)
      g[j] = f.derivative(e, particles.positions[j], particles.sides[j]);
  }
}

template <int Dim>
std::vector<std::string> seed_function_names() {
  if constexpr (Dim == 1) return {"eq13", "eq15", "eq29", "eq30", "eq31", "eq32"};
  else if constexpr (Dim == 2) return {"eq33"};
  else return {};
}

template <int Dim, typename Scalar>
PiecewisePolynomial<Dim, Scalar> seed_function(std::string_view equation) {
  using P = Polynomial<Dim, Scalar>;
  [[maybe_unused]] const auto two = [](const char* left, const char* right) {
    return PiecewisePolynomial<Dim, Scalar>().on_side(0, P::parse(left)).on_side(1, P::parse(right));
  };
  if constexpr (Dim == 1) {
    if (equation == "eq13") return two("100", "-x^2");
    if (equation == "eq15") return two("10*x", "-x^2");
    if (equation == "eq29") return two("x", "x + 5");
    if (equation == "eq30") return two("x", "x^2 + 10*x");
    if (equation == "eq31") return two("x^3", "x^3 + 10*x^2");
    if (equation == "eq32") return PiecewisePolynomial<Dim, Scalar>(P::parse("x^2"));
  } else if constexpr (Dim == 2) {
    if (equation == "eq33") return two("x^2 + y^2", "x^2 + y^2 + 10");
  }
  std::string known;
  for (const auto& n : seed_function_names<Dim>()) known += (known.empty() ? "" : ", ") + n;
  throw InputError("unknown seed function '" + std::string(equation) + "' for " + std::to_string(Dim) +
                   "D (known: " + (known.empty() ? std::string("none") : known) + ")");
}

template class Polynomial<1, double>;
template class Polynomial<2, double>;
template class Polynomial<3, double>;
template class Polynomial<1, long double>;
template class Polynomial<2, long double>;
template class Polynomial<3, long double>;
template class PiecewisePolynomial<1, double>;
template class PiecewisePolynomial<2, double>;
template class PiecewisePolynomial<3, double>;
template class PiecewisePolynomial<1, long double>;
template class PiecewisePolynomial<2, long double>;
template class PiecewisePolynomial<3, long double>;
template void sample_field<1, double>(ParticleSet<1, double>&, const std::string&, const PiecewisePolynomial<1, double>&, bool);
template void sample_field<2, double>(ParticleSet<2, double>&, const std::string&, const PiecewisePolynomial<2, double>&, bool);
template void sample_field<3, double>(ParticleSet<3, double>&, const std::string&, const PiecewisePolynomial<3, double>&, bool);
template void sample_field<1, long double>(ParticleSet<1, long double>&, const std::string&, const PiecewisePolynomial<1, long double>&, bool);
template void sample_field<2, long double>(ParticleSet<2, long double>&, const std::string&, const PiecewisePolynomial<2, long double>&, bool);
template void sample_field<3, long double>(ParticleSet<3, long double>&, const std::string&, const PiecewisePolynomial<3, long double>&, bool);
template std::vector<std::string> seed_function_names<1>();
template std::vector<std::string> seed_function_names<2>();
template std::vector<std::string> seed_function_names<3>();
template PiecewisePolynomial<1, double> seed_function<1, double>(std::string_view);
template PiecewisePolynomial<2, double> seed_function<2, double>(std::string_view);
template PiecewisePolynomial<3, double> seed_function<3, double>(std::string_view);
template PiecewisePolynomial<1, long double> seed_function<1, long double>(std::string_view);
template PiecewisePolynomial<2, long double> seed_function<2, long double>(std::string_view);
template PiecewisePolynomial<3, long double> seed_function<3, long double>(std::string_view);

}  // namespace mfv
