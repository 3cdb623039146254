#include "mfv/particle_files/particle_file.hpp"

#include "mfv/core/error.hpp"
#include "mfv/core/file.hpp"
#include "mfv/particle_files/hdf5.hpp"
#include "mfv/particle_files/vtk.hpp"
#include "mfv/particles/csv.hpp"

#include <algorithm>
#include <cctype>
#include <filesystem>

namespace mfv {

ParticleFormat particle_format(const std::string& path) {
  std::string ext = std::filesystem::path(path).extension().string();
  std::transform(ext.begin(), ext.end(), ext.begin(), [](unsigned char ch) { return static_cast<char>(std::tolower(ch)); });
  if (ext == ".vtu") return ParticleFormat::vtu;
  if (ext == ".vtp") return ParticleFormat::vtp;
  if (ext == ".h5" || ext == ".hdf5" || ext == ".h5part") return ParticleFormat::hdf5;
  return ParticleFormat::csv;
}

ParticleColumns read_particle_columns(const std::string& path, const ParticleFileOptions& options) {
  switch (particle_format(path)) {
    case ParticleFormat::vtu:
    case ParticleFormat::vtp: return parse_vtk_xml(read_file(path), path);
    case ParticleFormat::hdf5: return read_hdf5_columns(path, options.h5_group);
    case ParticleFormat::csv: break;
  }
  throw InputError(path + ": a CSV file is read as text (read_particles)");
}

int particle_file_dimension(const std::string& path, const ParticleFileOptions& options) {
  if (particle_format(path) == ParticleFormat::csv) return particle_csv_dimension(read_file(path), path);
  return columns_dimension(read_particle_columns(path, options));
}

template <int Dim, typename Scalar>
ParticleSet<Dim, Scalar> read_particles(const std::string& path, const ParticleFileOptions& options) {
  if (particle_format(path) == ParticleFormat::csv) return read_particle_csv<Dim, Scalar>(path);
  return particles_from_columns<Dim, Scalar>(read_particle_columns(path, options));
}

void write_particle_columns(const std::string& path, const ParticleColumns& columns, const ParticleFileOptions& options,
                            bool long_double) {
  switch (particle_format(path)) {
    case ParticleFormat::vtu: return write_file_atomically(path, format_vtk_xml(columns, false));
    case ParticleFormat::vtp: return write_file_atomically(path, format_vtk_xml(columns, true));
    case ParticleFormat::hdf5: return write_hdf5_columns(path, options.h5_group, columns, long_double);
    case ParticleFormat::csv: break;
  }
  throw InputError(path + ": not a VTK XML or HDF5 file name (.vtu, .vtp, .h5)");
}

template ParticleSet<1, double> read_particles<1, double>(const std::string&, const ParticleFileOptions&);
template ParticleSet<2, double> read_particles<2, double>(const std::string&, const ParticleFileOptions&);
template ParticleSet<3, double> read_particles<3, double>(const std::string&, const ParticleFileOptions&);
template ParticleSet<1, long double> read_particles<1, long double>(const std::string&, const ParticleFileOptions&);
template ParticleSet<2, long double> read_particles<2, long double>(const std::string&, const ParticleFileOptions&);
template ParticleSet<3, long double> read_particles<3, long double>(const std::string&, const ParticleFileOptions&);

}  // namespace mfv
