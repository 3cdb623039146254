// Multi-indices of the Taylor basis and their canonical order (docs/mathematics.md, "Notation").
#pragma once

#include "mfv/core/types.hpp"

#include <array>
#include <string>
#include <vector>

namespace mfv {

/// Exponents (a_x, a_y, a_z) of a monomial or a partial derivative D^a.
template <int Dim>
using MultiIndex = std::array<int, Dim>;

template <int Dim>
constexpr int degree(const MultiIndex<Dim>& a) {
  int s = 0;
  for (int c : a) s += c;
  return s;
}

/// Number of multi-indices with |a| <= k in Dim dimensions: C(k + Dim, Dim).
constexpr int n_taylor_terms(int dim, int k) {
  long num = 1, den = 1;
  for (int i = 1; i <= dim; ++i) {
    num *= k + i;
    den *= i;
  }
  return static_cast<int>(num / den);
}

/// All multi-indices with |a| <= k in canonical order: by degree, then by descending
/// exponent of x, then of y (d = 2, k = 2: 1, x, y, xx, xy, yy).
template <int Dim>
std::vector<MultiIndex<Dim>> taylor_basis(int k) {
  std::vector<MultiIndex<Dim>> out;
  for (int p = 0; p <= k; ++p) {
    if constexpr (Dim == 1) {
      out.push_back({p});
    } else if constexpr (Dim == 2) {
      for (int ax = p; ax >= 0; --ax) out.push_back({ax, p - ax});
    } else {
      for (int ax = p; ax >= 0; --ax)
        for (int ay = p - ax; ay >= 0; --ay) out.push_back({ax, ay, p - ax - ay});
    }
  }
  return out;
}

/// power e_c: the multi-index of D_c^power (D_x = axis_index(0, 1), D_yy = axis_index(1, 2)).
template <int Dim>
MultiIndex<Dim> axis_index(int c, int power) {
  MultiIndex<Dim> a{};
  a[static_cast<std::size_t>(c)] = power;
  return a;
}

/// The first derivatives D_x[, D_y, D_z] in canonical order (taylor_basis(1) without the value).
template <int Dim>
std::vector<MultiIndex<Dim>> first_derivatives() {
  std::vector<MultiIndex<Dim>> b;
  for (int c = 0; c < Dim; ++c) b.push_back(axis_index<Dim>(c, 1));
  return b;
}

/// The multi-indices of degree exactly p, in canonical order (taylor_basis(p) without the lower
/// degrees).
template <int Dim>
std::vector<MultiIndex<Dim>> homogeneous_basis(int p) {
  std::vector<MultiIndex<Dim>> b;
  for (const auto& a : taylor_basis<Dim>(p))
    if (degree<Dim>(a) == p) b.push_back(a);
  return b;
}

/// The Dim (Dim + 1) / 2 unknowns of a symmetric Dim x Dim tensor: the index pairs (a, c),
/// a <= c, row by row.
template <int Dim>
std::vector<std::array<int, 2>> symmetric_pairs() {
  std::vector<std::array<int, 2>> p;
  for (int a = 0; a < Dim; ++a)
    for (int c = a; c < Dim; ++c) p.push_back({a, c});
  return p;
}

/// The coefficient of a symmetric tensor's unknown p in S : T: T_aa on the diagonal, T_ac + T_ca
/// off it.
template <typename Tensor>
auto symmetric_contraction(const Tensor& t, const std::array<int, 2>& p) {
  return p[0] == p[1] ? t(p[0], p[0]) : t(p[0], p[1]) + t(p[1], p[0]);
}

/// Position of a in the canonical order (the inverse of taylor_basis).
template <int Dim>
int canonical_position(const MultiIndex<Dim>& a) {
  const int p = degree<Dim>(a);
  int pos = p == 0 ? 0 : n_taylor_terms(Dim, p - 1);
  if constexpr (Dim == 2) {
    pos += p - a[0];
  } else if constexpr (Dim == 3) {
    // Within degree p: blocks for ax = p, p-1, ..., each of size p - ax + 1.
    for (int ax = p; ax > a[0]; --ax) pos += p - ax + 1;
    pos += (p - a[0]) - a[1];
  }
  return pos;
}

/// Output column name of D^a: "value", "d_x", "d_xy", "d_xxz" (axis letters repeated).
template <int Dim>
std::string derivative_name(const MultiIndex<Dim>& a) {
  if (degree<Dim>(a) == 0) return "value";
  std::string s = "d_";
  constexpr char axes[3] = {'x', 'y', 'z'};
  for (int c = 0; c < Dim; ++c) s.append(static_cast<std::size_t>(a[c]), axes[c]);
  return s;
}

/// a! = a_x! a_y! a_z!.
template <int Dim>
constexpr long factorial(const MultiIndex<Dim>& a) {
  long f = 1;
  for (int c : a)
    for (int i = 2; i <= c; ++i) f *= i;
  return f;
}

/// The scaled Taylor monomial m_a(r) = r^a / a!.
template <int Dim, typename Scalar>
Scalar taylor_monomial(const MultiIndex<Dim>& a, const Vec<Dim, Scalar>& r) {
  Scalar v = 1;
  for (int c = 0; c < Dim; ++c)
    for (int e = 0; e < a[c]; ++e) v *= r[c];
  return v / static_cast<Scalar>(factorial<Dim>(a));
}

}  // namespace mfv
