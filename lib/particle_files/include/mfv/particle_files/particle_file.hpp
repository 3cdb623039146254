// Particle files of every format, chosen by the file name's extension (docs/formats.md):
//   .vtu, .vtp          VTK XML (mfv/particle_files/vtk.hpp)
//   .h5, .hdf5, .h5part HDF5, the datasets of one group (mfv/particle_files/hdf5.hpp)
//   anything else       the particle CSV (mfv/particles/csv.hpp)
// Every format gives the same particle set for the same numbers: the columns follow the CSV's
// names and rules (mfv/particles/columns.hpp).
#pragma once

#include "mfv/particles/columns.hpp"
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

/// Writes columns to a VTK XML or HDF5 file (by the extension), atomically; `long_double`: an
/// HDF5 file's float datasets in long double (exact), else double (VTK: always double).
/// InputError for a CSV path (the caller writes CSV text itself).
void write_particle_columns(const std::string& path, const ParticleColumns& columns, const ParticleFileOptions& options,
                            bool long_double);

}  // namespace mfv
