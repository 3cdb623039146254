// Particle sets: positions, volumes, side labels and named field columns.
#pragma once

#include "mfv/core/types.hpp"

#include <optional>
#include <string>
#include <vector>

namespace mfv {

/// A set of particles in Dim dimensions. Plain data (structure of arrays); every array has
/// size() entries. Field columns are named ("f", "f_x", ...); the DSPH prior gradient of a
/// field "f" is the set of columns f_x [, f_y [, f_z]].
template <int Dim, typename Scalar>
struct ParticleSet {
  std::vector<Vec<Dim, Scalar>> positions;
  std::vector<Scalar> volumes;  ///< V_j = m_j / rho_j > 0
  std::vector<int> sides;       ///< material / region label s_j
  bool sides_given = false;     ///< the labels came from the input (a CSV 'side' column)
  /// Each particle's own smoothing length h_j > 0 (a CSV 'h' column; mfv/core/smoothing.hpp):
  /// empty, or one per particle. Used only by an evaluation with Smoothing::per_particle.
  std::vector<Scalar> h;
  /// 1 for a wall particle (a CSV 'kind' column: fluid or wall, or 0/1): a neighbour of the fluid
  /// particles, never evaluated or judged itself. Empty, or one per particle; empty: all fluid.
  std::vector<char> wall;
  std::vector<std::string> field_names;
  std::vector<std::vector<Scalar>> fields;  ///< fields[c][j]: column c at particle j
  /// Free-text lines describing where the set came from (generator, parameters, seed); written
  /// as '#' comments at the top of a CSV file.
  std::vector<std::string> provenance;

  std::size_t size() const { return positions.size(); }
  bool is_wall(std::size_t j) const { return !wall.empty() && wall[j] != 0; }
  /// The fluid particles' indices, ascending (every particle without a kind column).
  std::vector<Index> fluid_indices() const;

  /// Appends one particle; fields get zeros (set them afterwards), h (if present) NaN, kind (if
  /// present) fluid.
  void add(const Vec<Dim, Scalar>& x, Scalar volume, int side = 0);

  /// Index of a field column, or nullopt.
  std::optional<std::size_t> find_field(const std::string& name) const;
  /// The values of a field column; throws InputError naming the available fields if absent.
  const std::vector<Scalar>& field(const std::string& name) const;
  /// Adds (or overwrites) a field column and returns it, sized to the particle count.
  std::vector<Scalar>& set_field(const std::string& name);
};

/// Column names of the prior gradient of field `name`: name_x [, name_y [, name_z]].
template <int Dim>
std::vector<std::string> prior_gradient_columns(const std::string& name);

}  // namespace mfv
