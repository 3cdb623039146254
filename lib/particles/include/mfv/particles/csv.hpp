// The particle file contract (docs/design.md, "Contracts").
//
// A header row of column names, then one row per particle; lines whose first non-blank
// character is '#' are comments, blank lines are ignored, CRLF line ends and a UTF-8 byte order
// mark are accepted. Columns:
//   x [, y [, z]]        coordinates; the dimension is the number of coordinate columns
//   volume               V_j > 0, or instead both
//   mass, density        m_j > 0 and rho_j > 0 (V_j = m_j / rho_j)
//   side                 optional integer label (default 0)
//   h                    optional smoothing length h_j > 0 of each particle (ParticleSet::h)
//   kind                 optional fluid or wall (or 0 / 1; default fluid): wall particles are
//                        neighbours, never evaluated (ParticleSet::wall)
//   anything else        a field column (finite numbers); f_x, f_y, f_z are the DSPH prior
//                        gradient of field f
// Numbers are parsed at the full precision of the scalar, locale-independently; NaN, infinity,
// overflow, empty cells and trailing characters are errors. Names are [A-Za-z_][A-Za-z0-9_]*,
// unique. Two particles at exactly the same position are an error. Every error is an
// InputError whose message names the file, the line and the column.
#pragma once

#include "mfv/particles/particle_set.hpp"

#include <string>
#include <string_view>

namespace mfv {

/// Dimension (1, 2 or 3) declared by the header of a particle CSV text.
int particle_csv_dimension(std::string_view text, const std::string& source);

/// Parses a particle CSV text; source names it in error messages. Throws InputError, also when
/// the header's dimension differs from Dim.
template <int Dim, typename Scalar>
ParticleSet<Dim, Scalar> parse_particle_csv(std::string_view text, const std::string& source);

/// Reads and parses a particle CSV file.
template <int Dim, typename Scalar>
ParticleSet<Dim, Scalar> read_particle_csv(const std::string& path);

/// The CSV text of a particle set: provenance as '#' lines, then x[,y,z],volume,side,fields...,
/// every number in its shortest round-trip form.
template <int Dim, typename Scalar>
std::string format_particle_csv(const ParticleSet<Dim, Scalar>& particles);

}  // namespace mfv
