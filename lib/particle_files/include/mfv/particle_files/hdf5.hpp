// HDF5 particle files: one 1-D dataset per column in a group (docs/formats.md, "HDF5"), as PySPH
// (/particles/<array>/arrays) and H5Part (/Step#0) lay them out. HDF5 is used in this
// translation unit only.
#pragma once

#include "mfv/particles/columns.hpp"

#include <string>
#include <string_view>

namespace mfv {

/// The datasets of `group` (a path in the file, "/" the root) as columns, in the order of their
/// names; subgroups and attributes are not read. Float datasets (16 to 128 bits) are read
/// through HDF5's conversion to long double, exact for float, double and long double; integer
/// datasets through 64-bit integers. InputError naming the file (and the dataset) when it is not
/// HDF5, is damaged, lacks the group, or holds a dataset that is not 1-D or not numeric. The file
/// is read in a child process (fork), so that a damaged file that crashes libhdf5 is an
/// InputError too.
ParticleColumns read_hdf5_columns(const std::string& path, const std::string& group);

/// What crosses from read_hdf5_columns' reading process: 'C', the column count, then per column
/// its name, where, integer flag, value count and the values' long double bytes (sizes as 64-bit
/// words of this machine's byte order); or 'E' and an InputError's message. The decoder throws
/// that message, and for anything else than a whole reply (cut short, a count beyond the bytes
/// that follow, bytes left over) an InputError naming `path`. Public for their round-trip test
/// and the decoder's fuzz target.
std::string encode_hdf5_reply(const ParticleColumns& columns);
ParticleColumns decode_hdf5_reply(std::string_view reply, const std::string& path);

/// Writes the columns as 1-D datasets of `group` (created with its parents) in a new file at
/// path, atomically (a temporary file renamed into place): integer columns as 64-bit integers,
/// the others as long double (`long_double`) or double.
void write_hdf5_columns(const std::string& path, const std::string& group, const ParticleColumns& columns, bool long_double);

}  // namespace mfv
