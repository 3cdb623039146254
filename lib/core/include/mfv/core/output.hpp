// What one output of a scheme estimates (docs/mathematics.md, "Operators").
#pragma once

#include "mfv/core/multi_index.hpp"

#include <string>
#include <vector>

namespace mfv {

/// A linear combination of partial derivatives of a scalar field at the evaluation point,
///   sum_t coefficient_t D^{a_t} f(x_i),
/// every term of the same order |a_t|. A derivative D^a is the one-term output named
/// derivative_name(a) ("value", "d_x", "d_xy"); the Laplacian is "lap" = sum_c D^{2 e_c}.
/// Schemes list their outputs as these (Scheme::outputs); the checks apply an output's exact
/// counterpart to their test fields (exact()).
template <int Dim>
struct Output {
  struct Term {
    MultiIndex<Dim> a{};
    int coefficient = 1;
    friend bool operator==(const Term&, const Term&) = default;
  };
  std::string name;
  std::vector<Term> terms;

  Output() = default;
  /// The derivative D^a (implicit: a derivative is an output).
  Output(const MultiIndex<Dim>& a) : name(derivative_name<Dim>(a)), terms{{a, 1}} {}  // NOLINT(google-explicit-constructor)
  Output(std::string n, std::vector<Term> t) : name(std::move(n)), terms(std::move(t)) {}

  /// |a| of its terms: an estimate scales like h^-order().
  int order() const { return terms.empty() ? 0 : degree<Dim>(terms.front().a); }
  /// Whether it is one derivative D^a (then derivative() is that a).
  bool is_derivative() const { return terms.size() == 1 && terms.front().coefficient == 1; }
  const MultiIndex<Dim>& derivative() const { return terms.front().a; }
  /// The exact value for a field whose derivatives are given: sum_t c_t d(a_t).
  template <typename Derivative>
  auto exact(const Derivative& d) const {
    decltype(d(terms.front().a)) s = 0;
    for (const auto& t : terms) s += static_cast<decltype(s)>(t.coefficient) * d(t.a);
    return s;
  }
  friend bool operator==(const Output&, const Output&) = default;
};

/// "lap": sum_c D^{2 e_c} f.
template <int Dim>
Output<Dim> laplacian_output() {
  std::vector<typename Output<Dim>::Term> t;
  for (int c = 0; c < Dim; ++c) t.push_back({axis_index<Dim>(c, 2), 1});
  return Output<Dim>("lap", std::move(t));
}

/// lap m_b(0) of the Taylor monomial m_b(rho) = rho^b / b!, whose D^a at 0 is 1 for a = b and 0
/// otherwise: 1 for b = 2 e_c, else 0.
template <int Dim, typename Scalar>
Scalar laplacian_at_origin(const MultiIndex<Dim>& b) {
  return laplacian_output<Dim>().exact([&](const MultiIndex<Dim>& a) { return a == b ? Scalar(1) : Scalar(0); });
}

/// The derivatives of a basis as outputs, in its order.
template <int Dim>
std::vector<Output<Dim>> derivative_outputs(const std::vector<MultiIndex<Dim>>& basis) {
  return std::vector<Output<Dim>>(basis.begin(), basis.end());
}

/// The outputs' names, in order.
template <int Dim>
std::vector<std::string> output_names(const std::vector<Output<Dim>>& outputs) {
  std::vector<std::string> names;
  for (const auto& o : outputs) names.push_back(o.name);
  return names;
}

}  // namespace mfv
