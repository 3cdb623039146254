// Particle files written by others (tests/particle_files/make_fixtures.py: VTK's writers in every
// encoding, meshio's, h5py in PySPH's and H5Part's layouts) give the particles of the same
// numbers as a CSV, bit for bit; what MFVerify writes reads back exactly; damaged files are
// InputErrors naming the file.
#define BOOST_TEST_MODULE particle_files
#include <boost/test/unit_test.hpp>

#include "mfv/core/error.hpp"
#include "mfv/core/file.hpp"
#include "mfv/particle_files/hdf5.hpp"
#include "mfv/particle_files/particle_file.hpp"
#include "mfv/particle_files/vtk.hpp"
#include "mfv/particles/csv.hpp"
#include "test_support.hpp"

#include <chrono>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <filesystem>
#include <string>
#include <vector>

namespace {

using mfv::ParticleFileOptions;
using mfv::ParticleSet;

std::string data(const std::string& name) { return mfv::test::source_path("tests/particle_files/data/" + name); }

/// Every number of two sets: equal (tolerance 0), or within `relative` of each other.
template <int Dim, typename Scalar>
void same_particles(const ParticleSet<Dim, Scalar>& a, const ParticleSet<Dim, Scalar>& b, const std::string& what, double relative = 0) {
  BOOST_TEST_REQUIRE(a.size() == b.size(), what);
  BOOST_TEST((a.field_names == b.field_names), what);
  BOOST_TEST((a.sides == b.sides), what);
  BOOST_TEST((a.wall == b.wall), what);
  const auto close = [&](Scalar x, Scalar y) { return relative == 0 ? x == y : std::fabs(x - y) <= relative * std::fabs(y); };
  bool ok = true;
  for (std::size_t i = 0; i < a.size(); ++i) {
    for (int d = 0; d < Dim; ++d) ok = ok && close(a.positions[i][d], b.positions[i][d]);
    ok = ok && close(a.volumes[i], b.volumes[i]) && (a.h.empty() || close(a.h[i], b.h[i]));
    for (std::size_t f = 0; f < a.fields.size() && f < b.fields.size(); ++f) ok = ok && close(a.fields[f][i], b.fields[f][i]);
  }
  BOOST_TEST(ok, what);
}

std::vector<std::string> files_matching(const std::string& prefix) {
  std::vector<std::string> out;
  for (const auto& e : std::filesystem::directory_iterator(data("")))
    if (e.path().filename().string().rfind(prefix, 0) == 0) out.push_back(e.path().filename().string());
  std::sort(out.begin(), out.end());
  return out;
}

}  // namespace

// VTK's writers: ascii, binary (UInt32 and UInt64 headers, big endian), zlib, appended raw and
// base64, in .vtu and .vtp, 2D and 3D: the CSV's particles exactly (ASCII too: VTK prints the
// shortest digits that read back to its doubles, which are read at the array's precision).
BOOST_AUTO_TEST_CASE(vtk_writers_in_every_encoding_give_the_csv_particles) {
  const auto csv2 = mfv::read_particle_csv<2, long double>(data("particles.csv"));
  const auto csv3 = mfv::read_particle_csv<3, long double>(data("particles3d.csv"));
  const auto files = files_matching("vtk-");
  BOOST_TEST(files.size() == 26u);
  for (const auto& f : files) {
    BOOST_TEST_REQUIRE(mfv::particle_file_dimension(data(f)) == (f.find("-3d-") != std::string::npos ? 3 : 2), f);
    if (f.find("-3d-") != std::string::npos)
      same_particles(mfv::read_particles<3, long double>(data(f)), csv3, f);
    else
      same_particles(mfv::read_particles<2, long double>(data(f)), csv2, f);
  }
}

// meshio's writers: binary and zlib exactly; its ASCII prints 12 significant digits ("{:.11e}"),
// so those values are the CSV's to 5e-12 relative.
BOOST_AUTO_TEST_CASE(meshio_writers_give_the_csv_particles) {
  const auto csv = mfv::read_particle_csv<2, double>(data("particles.csv"));
  same_particles(mfv::read_particles<2, double>(data("meshio-2d-binary.vtu")), csv, "binary");
  same_particles(mfv::read_particles<2, double>(data("meshio-2d-zlib.vtu")), csv, "zlib");
  same_particles(mfv::read_particles<2, double>(data("meshio-2d-ascii.vtu")), csv, "ascii", 5e-12);
}

// h5py: PySPH's layout (z = 0 in 2D, a subgroup and an attribute beside the datasets) in double,
// H5Part's in float32: the CSV's particles exactly, in both scalars.
BOOST_AUTO_TEST_CASE(hdf5_layouts_of_pysph_and_h5part_give_the_csv_particles) {
  const ParticleFileOptions pysph{"/particles/fluid/arrays"}, h5part{"/Step#0"};
  BOOST_TEST(mfv::particle_file_dimension(data("h5py-pysph.h5"), pysph) == 2);
  same_particles(mfv::read_particles<2, long double>(data("h5py-pysph.h5"), pysph),
                 mfv::read_particle_csv<2, long double>(data("particles.csv")), "pysph");
  same_particles(mfv::read_particles<2, double>(data("h5py-pysph.h5"), pysph), mfv::read_particle_csv<2, double>(data("particles.csv")),
                 "pysph, double");
  same_particles(mfv::read_particles<2, long double>(data("h5part-float32.h5"), h5part),
                 mfv::read_particle_csv<2, long double>(data("particles-f32.csv")), "h5part float32");
}

// What MFVerify writes reads back: HDF5 in long double exactly, VTK (double) to double's rounding.
BOOST_AUTO_TEST_CASE(written_files_read_back) {
  const auto p = mfv::read_particle_csv<3, long double>(data("particles3d.csv"));
  const mfv::test::TempDir dir("written");
  const auto cols = mfv::columns_of(p);
  for (const std::string name : {"p.h5", "p.vtu", "p.vtp"}) {
    const std::string path = (dir.path / name).string();
    mfv::write_particle_columns(path, cols, ParticleFileOptions{"/a/b"}, true);
    auto back = mfv::read_particles<3, long double>(path, ParticleFileOptions{"/a/b"});
    back.provenance = p.provenance;
    same_particles(back, p, name);  // the CSV's numbers are doubles: VTK's Float64 carries them exactly
  }
  // A long double that is not a double: HDF5 keeps it, VTK rounds it to the nearest double.
  auto q = p;
  q.volumes[0] = 1.0L / 3;
  const auto qc = mfv::columns_of(q);
  mfv::write_particle_columns((dir.path / "q.h5").string(), qc, {}, true);
  mfv::write_particle_columns((dir.path / "q.vtu").string(), qc, {}, true);
  const auto from_h5 = mfv::read_particles<3, long double>((dir.path / "q.h5").string());
  const auto from_vtu = mfv::read_particles<3, long double>((dir.path / "q.vtu").string());
  BOOST_TEST(from_h5.volumes[0] == 1.0L / 3);
  BOOST_TEST(from_vtu.volumes[0] == static_cast<long double>(1.0 / 3));
  std::size_t files = 0;
  for (const auto& e : std::filesystem::directory_iterator(dir.path)) {
    ++files;
    BOOST_TEST(e.path().filename().string().find(".tmp") == std::string::npos, e.path().string());  // no temporary file left
  }
  BOOST_TEST(files == 5u);
}

// Damaged VTK XML: each an InputError naming the file and what is wrong.
BOOST_AUTO_TEST_CASE(damaged_vtk_files_are_refused_naming_the_file) {
  const std::string good = mfv::read_file(data("vtk-2d-binary-zlib.vtu"));
  const std::string raw = mfv::read_file(data("vtk-2d-appended-raw.vtu"));
  const auto refused = [](const std::string& bytes, const std::string& says) {
    try {
      (void)mfv::particles_from_columns<2, double>(mfv::parse_vtk_xml(bytes, "bad.vtu"));
    } catch (const mfv::InputError& e) {
      const std::string what = e.what();
      BOOST_TEST((what.rfind("bad.vtu: ", 0) == 0 && what.find(says) != std::string::npos), what + " | expected: " + says);
      return;
    }
    BOOST_ERROR("accepted: expected " + says);
  };
  refused(good.substr(0, good.size() / 2), "XML error");
  refused(raw.substr(0, raw.size() - 40), "AppendedData");
  const auto data_start = raw.find("_", raw.find("<AppendedData")) + 1;
  refused(raw.substr(0, data_start + 30) + "\n</AppendedData></VTKFile>\n", "is not within the AppendedData (31 bytes)");
  const auto points = raw.find("offset=\"", raw.find("<Points>")) + 8;
  const auto points_at = std::stoul(raw.substr(points));
  refused(raw.substr(0, data_start + points_at + 20) + "</AppendedData></VTKFile>\n", "Points: the block is truncated");
  std::string s = good;
  s.replace(s.find("vtkZLibDataCompressor"), 21, "vtkLZ4DataCompressor");
  refused(s, "compressor");
  s = good;
  const auto f = s.find("Name=\"f\"");
  const auto text = s.find('>', f) + 1;
  s[text + 30] = '!';
  refused(s, "array 'f': its text is not base64");
  s = good;
  s.replace(s.find("Name=\"volume\""), 13, "Name=\"volumes\"");
  refused(s, "no 'volume'");
  s = good;
  s.replace(s.find("type=\"UnstructuredGrid\""), 23, "type=\"ImageData\"");
  refused(s, "VTKFile type 'ImageData'");
  s = mfv::read_file(data("vtk-2d-ascii.vtu"));
  const auto fa = s.find('>', s.find("Name=\"f\"")) + 1;
  s.insert(fa, " nan ");
  refused(s, "values, expected 20");
  s = mfv::read_file(data("vtk-2d-ascii.vtu"));
  s.replace(s.find('>', s.find("Name=\"f\"")) + 1, 0, "\n");
  const auto tok = s.find_first_not_of(" \n", s.find('>', s.find("Name=\"f\"")) + 1);
  s.replace(tok, s.find_first_of(" \n", tok) - tok, "nan");
  refused(s, "array 'f': particle 0: nan is not a finite number");
  s = good;
  s.replace(s.find("type=\"Float64\" Name=\"f\""), 23, "type=\"String\" Name=\"f\"");
  refused(s, "type 'String' is not a numeric type");
}

// Damaged or unsuitable HDF5: not HDF5, truncated, no such group, a 2-D dataset, strings, a
// column of another length.
BOOST_AUTO_TEST_CASE(damaged_hdf5_files_are_refused_naming_the_file) {
  const mfv::test::TempDir dir("damaged-h5");
  const auto refused = [](const std::string& path, const std::string& group, const std::string& says) {
    try {
      (void)mfv::read_particles<2, double>(path, ParticleFileOptions{group});
    } catch (const mfv::InputError& e) {
      const std::string what = e.what();
      BOOST_TEST((what.rfind(path + ": ", 0) == 0 && what.find(says) != std::string::npos), what + " | expected: " + says);
      return;
    }
    BOOST_ERROR(path + " accepted: expected " + says);
  };
  const std::string text = (dir.path / "text.h5").string(), cut = (dir.path / "cut.h5").string();
  mfv::write_file_atomically(text, "x,y,volume\n0,0,1\n");
  refused(text, "/", "not an HDF5 file");
  const std::string good = mfv::read_file(data("h5py-pysph.h5"));
  mfv::write_file_atomically(cut, good.substr(0, good.size() / 2));
  refused(cut, "/particles/fluid/arrays", "");
  refused(data("h5py-pysph.h5"), "/particles/solid/arrays", "no group '/particles/solid/arrays'");
  // Found by fuzz_hdf5: a file on which libhdf5 loops, allocating; its child process meets the
  // address-space bound (or, under a sanitizer, the deadline of 10 s) and the file is refused.
  const auto start = std::chrono::steady_clock::now();
  refused(mfv::test::source_path("tests/corpus/particle_files/loops_libhdf5.h5"), "/particles/fluid/arrays", "");
  BOOST_TEST(std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count() < 15);
  refused(mfv::test::source_path("tests/corpus/particle_files/crashes_libhdf5.h5"), "/", "damaged: libhdf5 crashed reading it");
  refused(data("h5py-pysph.h5"), "/particles/fluid", "holds no dataset");
  mfv::ParticleColumns c = mfv::columns_of(mfv::read_particle_csv<2, double>(data("particles.csv")));
  c.columns[3].values.pop_back();
  const std::string short_column = (dir.path / "short.h5").string();
  mfv::write_hdf5_columns(short_column, "/", c, false);
  refused(short_column, "/", "19 values");
}

// The reading process's reply: a file's columns cross whole (names, places, integer flags and
// every long double's bits), and a reply that is not whole is an InputError naming the file, at
// every length it can be cut to, with a value count that would wrap when multiplied by the
// value's size, and with a byte too many.
BOOST_AUTO_TEST_CASE(the_reading_process_reply_crosses_whole_or_is_refused) {
  const auto c = mfv::read_hdf5_columns(data("h5py-pysph.h5"), "/particles/fluid/arrays");
  BOOST_TEST_REQUIRE(c.columns.size() >= 3u);
  const std::string reply = mfv::encode_hdf5_reply(c);
  const auto back = mfv::decode_hdf5_reply(reply, "f.h5");
  BOOST_TEST_REQUIRE(back.columns.size() == c.columns.size());
  for (std::size_t k = 0; k < c.columns.size(); ++k) {
    BOOST_TEST(back.columns[k].name == c.columns[k].name);
    BOOST_TEST(back.columns[k].where == c.columns[k].where);
    BOOST_TEST(back.columns[k].integer == c.columns[k].integer);
    BOOST_TEST(back.columns[k].values.size() == c.columns[k].values.size());
    BOOST_TEST(std::memcmp(back.columns[k].values.data(), c.columns[k].values.data(), c.columns[k].values.size() * sizeof(long double)) == 0);
  }
  const auto refused = [](const std::string& bytes, const std::string& says) {
    try {
      (void)mfv::decode_hdf5_reply(bytes, "f.h5");
    } catch (const mfv::InputError& e) {
      return std::string(e.what()).find(says) != std::string::npos;
    }
    return false;
  };
  std::size_t cut_refused = 0;
  for (std::size_t n = 0; n < reply.size(); ++n) cut_refused += refused(reply.substr(0, n), "f.h5: cannot read it: the reading process's output is incomplete");
  BOOST_TEST(cut_refused == reply.size());
  BOOST_TEST(refused(reply + "x", "output is incomplete"));
  BOOST_TEST(refused("Ef.h5: no group '/x'", "f.h5: no group '/x'"));
  // The fuzz target's seed written by tests/fuzz/seeds/make_hdf5_reply.py (the CSV's columns
  // through Python's doubles) is a reply of this format: the CSV's particles in double.
  const auto seed = mfv::decode_hdf5_reply(mfv::read_file(mfv::test::source_path("tests/fuzz/seeds/hdf5_reply/pysph-2d.bin")), "seed");
  same_particles(mfv::particles_from_columns<2, double>(seed), mfv::read_particle_csv<2, double>(data("particles.csv")), "the seed");
  // One column "a" whose count is 2^60: 2^60 * 16 wraps to 0.
  std::string wrap = "C";
  const auto word = [&](std::uint64_t v) { wrap.append(reinterpret_cast<const char*>(&v), sizeof v); };
  word(1), word(1), wrap += "a", word(0), word(0), word(std::uint64_t{1} << 60);
  BOOST_TEST(refused(wrap, "output is incomplete"));
}
