// Internal to the schemes: the pair-form operators (pair_schemes.cpp).
#pragma once

#include "mfv/schemes/scheme.hpp"

#include <memory>
#include <string>
#include <string_view>
#include <vector>

namespace mfv {

/// sph-sym, brookshaw, morris, fatehi-manzari.
std::vector<std::string> pair_scheme_names();

/// One of pair_scheme_names(), or nullptr for another name.
template <int Dim, typename Scalar>
std::unique_ptr<Scheme<Dim, Scalar>> make_pair_scheme(std::string_view name);

/// The Laplacian of sph, sum_j V_j (f_j - f_i) lap W_ij (named "sph"; output "lap").
template <int Dim, typename Scalar>
std::unique_ptr<Scheme<Dim, Scalar>> make_sph_laplacian();

}  // namespace mfv
