// Particle files of every format, chosen by the file name's extension (docs/formats.md):
//   .vtu, .vtp          VTK XML (mfv/particle_files/vtk.hpp)
//   .h5, .hdf5, .h5part HDF5, the datasets of one group (mfv/particle_files/hdf5.hpp)
//   anything else       the particle CSV (mfv/particles/csv.hpp)
// Every format gives the same particle set for the same numbers: the columns follow the CSV's
// names and rules (mfv/particles/columns.hpp).
#pragma once

#include "mfv/core/file.hpp"
#include "mfv/particles/columns.hpp"
#include "mfv/particles/csv.hpp"
#include "mfv/particles/particle_set.hpp"

#include <string>

namespace mfv {

enum class ParticleFormat { csv, vtu, vtp, hdf5 };

ParticleFormat particle_format(const std::string& path);

struct ParticleFileOptions {
  std::string h5_group = "/";  ///< the group of an HDF5 file's datasets
};

/// The columns of a VTK XML or HDF5 file (not CSV). InputError naming the file.
ParticleColumns read_particle_columns(const std::string& path, const ParticleFileOptions& options = {});

/// Dimension (1, 2 or 3) of the particles in a file of any format.
int particle_file_dimension(const std::string& path, const ParticleFileOptions& options = {});

/// The particles of a file of any format. InputError naming the file (and line, column, array or
/// dataset), also when the dimension is not Dim.
template <int Dim, typename Scalar>
ParticleSet<Dim, Scalar> read_particles(const std::string& path, const ParticleFileOptions& options = {});

/// Reads a particle file of any format once and returns f(ParticleSet<D, Scalar>) for its
/// dimension D (what particle_file_dimension and read_particles would do with two reads).
template <typename Scalar, typename F>
auto visit_particles(const std::string& path, const ParticleFileOptions& options, F&& f) {
  if (particle_format(path) == ParticleFormat::csv) {
    const std::string text = read_file(path);
    switch (particle_csv_dimension(text, path)) {
      case 1: return f(parse_particle_csv<1, Scalar>(text, path));
      case 2: return f(parse_particle_csv<2, Scalar>(text, path));
      default: return f(parse_particle_csv<3, Scalar>(text, path));
    }
  }
  const ParticleColumns c = read_particle_columns(path, options);
  switch (columns_dimension(c)) {
    case 1: return f(particles_from_columns<1, Scalar>(c));
    case 2: return f(particles_from_columns<2, Scalar>(c));
    default: return f(particles_from_columns<3, Scalar>(c));
  }
}

/// Writes columns to a VTK XML or HDF5 file (by the extension), atomically; `long_double`: an
/// HDF5 file's float datasets in long double (exact), else double (VTK: always double).
/// InputError for a CSV path (the caller writes CSV text itself).
void write_particle_columns(const std::string& path, const ParticleColumns& columns, const ParticleFileOptions& options,
                            bool long_double);

}  // namespace mfv
