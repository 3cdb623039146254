// Particle sets as named columns: what binary particle files hold (VTK XML point data, HDF5
// datasets, docs/formats.md), read under the rules of the particle CSV (mfv/particles/csv.hpp).
//
// The columns carry the CSV's names: x [, y [, z]], volume (or mass and density), side, h, kind
// (0 fluid, 1 wall) and the fields. Values are held in long double, which holds every float,
// double and 64-bit integer value exactly, so a file's numbers reach a ParticleSet<Dim, double>
// or <Dim, long double> rounded once at most (not at all from a double or long double file
// into the same scalar).
#pragma once

#include "mfv/particles/particle_set.hpp"

#include <string>
#include <vector>

namespace mfv {

/// One named column: a number per particle, and where it came from in messages.
struct Column {
  std::string name;
  std::vector<long double> values;
  std::string where;       ///< e.g. "array 'volume'" or "dataset '/particles/fluid/arrays/volume'"
  bool integer = false;    ///< stored as integers (written back as integers)
};

/// The columns of one file, all of one length.
struct ParticleColumns {
  std::string source;  ///< the file, in messages
  std::vector<Column> columns;

  const Column* find(const std::string& name) const;
  std::size_t size() const { return columns.empty() ? 0 : columns.front().values.size(); }
};

/// Appends a column named `name` of n values value(0), ..., value(n - 1), converted to long double.
template <typename Value>
void add_column(ParticleColumns& c, const std::string& name, bool integer, std::size_t n, const Value& value) {
  Column col{name, std::vector<long double>(n), "column '" + name + "'", integer};
  for (std::size_t i = 0; i < n; ++i) col.values[i] = static_cast<long double>(value(i));
  c.columns.push_back(std::move(col));
}

/// Drops the trailing coordinate columns (z, then y) that are zero at every particle: VTK points
/// always have three coordinates and PySPH writes z = 0 in 2D, so a set with z = 0 everywhere is
/// 2D, one with y = z = 0 everywhere 1D.
void drop_zero_axes(ParticleColumns& c);

/// Dimension (1, 2 or 3): the coordinate columns present (x, then y, then z). InputError naming
/// the file when x is missing or z comes without y.
int columns_dimension(const ParticleColumns& c);

/// A particle set from columns, by the CSV's rules: volume > 0 (or mass and density > 0), side an
/// integer, h > 0, kind 0 or 1, every number finite, no two particles at the same position, the
/// columns of equal length. InputError naming the file, the column and the particle.
template <int Dim, typename Scalar>
ParticleSet<Dim, Scalar> particles_from_columns(const ParticleColumns& c);

/// The columns of a particle set, as the CSV writes them: x[,y,z], volume, side, h, kind, fields.
template <int Dim, typename Scalar>
ParticleColumns columns_of(const ParticleSet<Dim, Scalar>& particles);

}  // namespace mfv
