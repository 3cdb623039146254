// VTK XML particle files: UnstructuredGrid (.vtu) and PolyData (.vtp), the points and their
// point data (docs/formats.md, "VTK XML").
//
// Read: every encoding VTK and meshio write: format="ascii", format="binary" (base64, the header
// and the data encoded together or apart), format="appended" with AppendedData encoding="raw" or
// "base64"; uncompressed or compressor="vtkZLibDataCompressor"; header_type UInt32 or UInt64;
// byte_order LittleEndian or BigEndian; the types Int8 ... UInt64, Float32, Float64; one piece or
// several (concatenated). The points give x, y, z (trailing axes zero at every point dropped:
// mfv/particles/columns.hpp); a point-data array of one component is the column of its name, one
// of two or three components the columns NAME_x, NAME_y [, NAME_z]. Cells, cell data and field
// data are not read.
#pragma once

#include "mfv/particles/columns.hpp"

#include <string>
#include <string_view>

namespace mfv {

/// The columns of a VTK XML file's bytes; `source` names it in messages. InputError naming the
/// file and the array (and the value, for ASCII) for anything malformed: not XML, another
/// VTKFile type, an unknown encoding, type or compressor, a truncated or corrupt block, an array
/// of the wrong length or number of components.
ParticleColumns parse_vtk_xml(std::string_view bytes, const std::string& source);

/// A VTK XML file of the columns: x [, y [, z]] as the points (z, y = 0 when absent), every other
/// column as point data (Float64, or Int64 for integer columns), in base64 binary with zlib
/// compression and a header of UInt64; a vertex cell per point, so that ParaView draws them.
/// `polydata`: a .vtp (PolyData, Verts), else a .vtu (UnstructuredGrid, Cells).
std::string format_vtk_xml(const ParticleColumns& columns, bool polydata);

}  // namespace mfv
