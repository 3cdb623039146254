#include "mfv/particle_files/hdf5.hpp"

#include "mfv/core/error.hpp"

#include <hdf5.h>

#include <fmt/format.h>

#include <poll.h>
#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cfloat>
#include <chrono>
#include <csignal>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <memory>
#include <string_view>
#include <vector>

#if defined(__SANITIZE_ADDRESS__)
#define MFV_ADDRESS_SANITIZER 1
#elif defined(__has_feature)
#if __has_feature(address_sanitizer)
#define MFV_ADDRESS_SANITIZER 1
#endif
#endif

namespace mfv {

namespace {

/// An HDF5 identifier closed on scope exit.
struct Handle {
  hid_t id = H5I_INVALID_HID;
  herr_t (*close)(hid_t) = nullptr;
  Handle(hid_t i, herr_t (*c)(hid_t)) : id(i), close(c) {}
  ~Handle() {
    if (id >= 0 && close) close(id);
  }
  Handle(const Handle&) = delete;
  Handle& operator=(const Handle&) = delete;
  bool ok() const { return id >= 0; }
};

/// HDF5 prints its error stack to stderr unless told not to: the errors become InputErrors here.
void quiet_hdf5() {
  static const bool done = [] {
    H5Eset_auto2(H5E_DEFAULT, nullptr, nullptr);
    return true;
  }();
  (void)done;
}

std::string joined(const std::string& group, const std::string& name) {
  return group == "/" ? "/" + name : group + "/" + name;
}

}  // namespace

namespace {

ParticleColumns read_in_this_process(const std::string& path, const std::string& group_path) {
  quiet_hdf5();
  const auto fail = [&](const std::string& what) { throw InputError(path + ": " + what); };
  {
    std::error_code ec;
    if (!std::filesystem::is_regular_file(path, ec)) fail("cannot read: no such file");
  }
  if (H5Fis_hdf5(path.c_str()) <= 0) fail("not an HDF5 file (no HDF5 signature)");
  const Handle file(H5Fopen(path.c_str(), H5F_ACC_RDONLY, H5P_DEFAULT), H5Fclose);
  if (!file.ok()) fail("not a readable HDF5 file (damaged or truncated)");
  const std::string group = group_path.empty() ? "/" : group_path;
  if (group != "/") {
    // H5Lexists fails on a path whose parent is missing too; the parents are tried one by one.
    for (std::size_t at = group.find('/', 1);; at = group.find('/', at + 1)) {
      const std::string part = group.substr(0, at);
      const htri_t exists = H5Lexists(file.id, part.c_str(), H5P_DEFAULT);
      if (exists < 0) fail(fmt::format("'{}' cannot be read (damaged?)", part));
      if (exists == 0) fail(fmt::format("no group '{}' (--h5-group: PySPH writes /particles/<array>/arrays, H5Part /Step#0)", group));
      if (at == std::string::npos) break;
    }
  }
  const Handle g(H5Gopen2(file.id, group.c_str(), H5P_DEFAULT), H5Gclose);
  if (!g.ok()) fail(fmt::format("'{}' is not a group", group));
  H5G_info_t info;
  if (H5Gget_info(g.id, &info) < 0) fail(fmt::format("group '{}' cannot be read (damaged?)", group));
  ParticleColumns c;
  c.source = path;
  for (hsize_t k = 0; k < info.nlinks; ++k) {
    const ssize_t len = H5Lget_name_by_idx(g.id, ".", H5_INDEX_NAME, H5_ITER_INC, k, nullptr, 0, H5P_DEFAULT);
    if (len < 0) fail(fmt::format("group '{}': link {} cannot be read (damaged?)", group, k));
    std::string name(static_cast<std::size_t>(len) + 1, '\0');
    H5Lget_name_by_idx(g.id, ".", H5_INDEX_NAME, H5_ITER_INC, k, name.data(), name.size(), H5P_DEFAULT);
    name.resize(static_cast<std::size_t>(len));
    const std::string where = fmt::format("dataset '{}'", joined(group, name));
    H5O_info_t oinfo;
    if (H5Oget_info_by_name2(g.id, name.c_str(), &oinfo, H5O_INFO_BASIC, H5P_DEFAULT) < 0)
      fail(fmt::format("'{}' cannot be read (damaged, or a dangling link?)", joined(group, name)));
    if (oinfo.type != H5O_TYPE_DATASET) continue;  // subgroups (PySPH's constants, ...) are not columns
    const Handle ds(H5Dopen2(g.id, name.c_str(), H5P_DEFAULT), H5Dclose);
    if (!ds.ok()) fail(where + ": cannot be opened (damaged?)");
    const Handle space(H5Dget_space(ds.id), H5Sclose);
    const Handle type(H5Dget_type(ds.id), H5Tclose);
    if (!space.ok() || !type.ok()) fail(where + ": its dataspace or type cannot be read (damaged?)");
    const int rank = H5Sget_simple_extent_ndims(space.id);
    if (rank != 1)
      fail(fmt::format("{}: rank {}, expected a 1-D dataset (one value per particle; a vector as NAME_x, NAME_y, NAME_z)", where, rank));
    hsize_t n = 0;
    H5Sget_simple_extent_dims(space.id, &n, nullptr);
    const H5T_class_t cls = H5Tget_class(type.id);
    if (cls != H5T_FLOAT && cls != H5T_INTEGER)
      fail(where + ": not numeric (an integer or float dataset is a column; strings, compounds and the like are not)");
    if (n > (hsize_t{1} << 36)) fail(where + ": too many values");
    Column col;
    col.name = name;
    col.where = where;
    col.integer = cls == H5T_INTEGER;
    col.values.resize(static_cast<std::size_t>(n));
    herr_t rc = 0;
    if (cls == H5T_FLOAT) {
      rc = H5Dread(ds.id, H5T_NATIVE_LDOUBLE, H5S_ALL, H5S_ALL, H5P_DEFAULT, col.values.data());
    } else if (H5Tget_sign(type.id) == H5T_SGN_NONE) {
      std::vector<unsigned long long> v(static_cast<std::size_t>(n));
      rc = H5Dread(ds.id, H5T_NATIVE_ULLONG, H5S_ALL, H5S_ALL, H5P_DEFAULT, v.data());
      for (std::size_t i = 0; i < v.size(); ++i) col.values[i] = static_cast<long double>(v[i]);
    } else {
      std::vector<long long> v(static_cast<std::size_t>(n));
      rc = H5Dread(ds.id, H5T_NATIVE_LLONG, H5S_ALL, H5S_ALL, H5P_DEFAULT, v.data());
      for (std::size_t i = 0; i < v.size(); ++i) col.values[i] = static_cast<long double>(v[i]);
    }
    if (rc < 0) fail(where + ": its values cannot be read (damaged or truncated?)");
    c.columns.push_back(std::move(col));
  }
  if (c.columns.empty()) fail(fmt::format("group '{}' holds no dataset (--h5-group names the group of the columns)", group));
  drop_zero_axes(c);
  return c;
}

// The columns cross from the reading process as: 'C', the column count, then per column its
// name, where, integer flag, value count and values (long double bytes); or 'E' and the message
// of an InputError.
void put(std::string& out, const void* p, std::size_t n) { out.append(static_cast<const char*>(p), n); }
void put_size(std::string& out, std::uint64_t v) { put(out, &v, sizeof v); }
void put_text(std::string& out, const std::string& t) {
  put_size(out, t.size());
  out += t;
}

struct Cursor {
  std::string_view in;
  bool ok = true;
  std::string_view take(std::size_t n) {
    if (n > in.size()) {
      ok = false;
      return {};
    }
    const auto t = in.substr(0, n);
    in.remove_prefix(n);
    return t;
  }
  std::uint64_t size() {
    std::uint64_t v = 0;
    const auto t = take(sizeof v);
    if (ok) std::memcpy(&v, t.data(), sizeof v);
    return v;
  }
  std::string text() { return std::string(take(size())); }
};

bool write_all(int fd, const std::string& bytes) {
  std::size_t done = 0;
  while (done < bytes.size()) {
    const ssize_t n = ::write(fd, bytes.data() + done, bytes.size() - done);
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0) return false;
    done += static_cast<std::size_t>(n);
  }
  return true;
}

}  // namespace

// libhdf5 is not robust against damaged files: some crash it (a fuzzed file made 1.10.8 read
// through a null pointer in H5Gget_info). The file is therefore read in a child process; the
// columns, or the InputError, come back through a pipe, and a child that dies says the file is
// damaged.
ParticleColumns read_hdf5_columns(const std::string& path, const std::string& group_path) {
  int fds[2];
  if (::pipe(fds) != 0) throw InputError(path + ": cannot read it: no pipe for the reading process");
  std::fflush(nullptr);
  const pid_t pid = ::fork();
  if (pid < 0) {
    ::close(fds[0]);
    ::close(fds[1]);
    throw InputError(path + ": cannot read it: no process to read it in");
  }
  if (pid == 0) {
    ::close(fds[0]);
    // A fault is the file's: the child dies by it (a sanitizer's handler, which would report it
    // and exit, is replaced by the default action), and the parent names the signal.
    for (const int sig : {SIGSEGV, SIGBUS, SIGFPE, SIGILL}) std::signal(sig, SIG_DFL);
    // A looping libhdf5 also allocates (3 GB in 10 s on one damaged file): the child's address
    // space may grow by 1 GB and 32 bytes per byte of the file (the columns take about 2 in long
    // double) beyond what it inherited. Not under a sanitizer, whose shadow memory is a
    // reservation of terabytes.
#ifndef MFV_ADDRESS_SANITIZER
    std::error_code size_error;
    const auto size = std::filesystem::file_size(path, size_error);
    unsigned long long pages = 0;
    if (std::FILE* statm = std::fopen("/proc/self/statm", "r")) {
      if (std::fscanf(statm, "%llu", &pages) != 1) pages = 0;
      std::fclose(statm);
    }
    const rlim_t limit = static_cast<rlim_t>(pages) * static_cast<rlim_t>(::sysconf(_SC_PAGESIZE)) + (rlim_t{1} << 30) +
                         (size_error ? 0 : 32 * static_cast<rlim_t>(size));
    const rlimit bound{limit, limit};
    ::setrlimit(RLIMIT_AS, &bound);
#endif
    std::string out;
    try {
      out = encode_hdf5_reply(read_in_this_process(path, group_path));
    } catch (const InputError& e) {
      out = std::string("E") + e.what();
    } catch (const std::exception& e) {
      out = std::string("E") + path + ": cannot read it: " + e.what();
    }
    ::_exit(write_all(fds[1], out) ? 0 : 3);
  }
  ::close(fds[1]);
  // Some damaged files send libhdf5 round a loop for ever: the child has 10 s and 1 s per 20 MB of
  // the file to finish.
  std::error_code ec;
  const auto file_bytes = std::filesystem::file_size(path, ec);
  const double allowed = 10 + (ec ? 0.0 : static_cast<double>(file_bytes) / 20e6);
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::duration<double>(allowed);
  std::string in;
  char buffer[65536];
  bool late = false;
  while (true) {
    const auto left = std::chrono::duration_cast<std::chrono::milliseconds>(deadline - std::chrono::steady_clock::now()).count();
    if (left <= 0) {
      late = true;
      break;
    }
    pollfd p{fds[0], POLLIN, 0};
    const int ready = ::poll(&p, 1, static_cast<int>(std::min<long long>(left, 1000)));
    if (ready < 0 && errno == EINTR) continue;
    if (ready < 0) break;
    if (ready == 0) continue;
    const ssize_t n = ::read(fds[0], buffer, sizeof buffer);
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0) break;
    in.append(buffer, static_cast<std::size_t>(n));
  }
  ::close(fds[0]);
  if (late) ::kill(pid, SIGKILL);
  int status = 0;
  while (::waitpid(pid, &status, 0) < 0 && errno == EINTR) {
  }
  if (late) throw InputError(fmt::format("{}: damaged: libhdf5 did not finish reading it within {:.0f} s", path, allowed));
  if (WIFSIGNALED(status))
    throw InputError(fmt::format("{}: damaged: libhdf5 crashed reading it (signal {})", path, WTERMSIG(status)));
  if (!WIFEXITED(status) || WEXITSTATUS(status) != 0 || in.empty())
    throw InputError(fmt::format("{}: damaged: libhdf5 failed reading it (exit {})", path, WIFEXITED(status) ? WEXITSTATUS(status) : -1));
  return decode_hdf5_reply(in, path);
}

std::string encode_hdf5_reply(const ParticleColumns& c) {
  std::string out = "C";
  put_size(out, c.columns.size());
  for (const auto& col : c.columns) {
    put_text(out, col.name);
    put_text(out, col.where);
    put_size(out, col.integer ? 1 : 0);
    put_size(out, col.values.size());
    put(out, col.values.data(), col.values.size() * sizeof(long double));
  }
  return out;
}

ParticleColumns decode_hdf5_reply(std::string_view in, const std::string& path) {
  const auto incomplete = [&] { return InputError(path + ": cannot read it: the reading process's output is incomplete"); };
  if (in.empty()) throw incomplete();
  if (in[0] == 'E') throw InputError(std::string(in.substr(1)));
  if (in[0] != 'C') throw incomplete();
  Cursor cur{in.substr(1)};
  ParticleColumns c;
  c.source = path;
  const std::uint64_t n_columns = cur.size();
  for (std::uint64_t k = 0; cur.ok && k < n_columns; ++k) {
    Column col;
    col.name = cur.text();
    col.where = cur.text();
    col.integer = cur.size() != 0;
    const std::uint64_t n = cur.size();
    if (!cur.ok || n > cur.in.size() / sizeof(long double)) throw incomplete();  // (n * 16 could wrap)
    const auto bytes = cur.take(n * sizeof(long double));
    col.values.resize(n);
    if (n > 0) std::memcpy(col.values.data(), bytes.data(), bytes.size());  // (an empty vector's data() may be null)
    c.columns.push_back(std::move(col));
  }
  if (!cur.ok || !cur.in.empty()) throw incomplete();
  return c;
}

void write_hdf5_columns(const std::string& path, const std::string& group, const ParticleColumns& c, bool long_double) {
  quiet_hdf5();
  const std::filesystem::path target(path);
  const std::filesystem::path tmp =
      (target.has_parent_path() ? target.parent_path() : std::filesystem::path(".")) /
      fmt::format(".{}.tmp.{}", target.filename().string(), static_cast<long>(getpid()));
  const auto fail = [&](const std::string& what) {
    std::error_code ec;
    std::filesystem::remove(tmp, ec);
    throw InputError(path + ": " + what);
  };
  {
    const Handle file(H5Fcreate(tmp.c_str(), H5F_ACC_TRUNC, H5P_DEFAULT, H5P_DEFAULT), H5Fclose);
    if (!file.ok()) fail("cannot create the file (is its directory writable?)");
    hid_t where = file.id;
    std::unique_ptr<Handle> g;
    // No modification times in the objects' headers: the same columns, the same bytes.
    const Handle gcpl(H5Pcreate(H5P_GROUP_CREATE), H5Pclose), dcpl(H5Pcreate(H5P_DATASET_CREATE), H5Pclose);
    H5Pset_obj_track_times(gcpl.id, 0);
    H5Pset_obj_track_times(dcpl.id, 0);
    if (!group.empty() && group != "/") {
      const Handle lcpl(H5Pcreate(H5P_LINK_CREATE), H5Pclose);
      H5Pset_create_intermediate_group(lcpl.id, 1);
      g = std::make_unique<Handle>(H5Gcreate2(file.id, group.c_str(), lcpl.id, gcpl.id, H5P_DEFAULT), H5Gclose);
      if (!g->ok()) fail(fmt::format("cannot create the group '{}'", group));
      where = g->id;
    }
    for (const auto& col : c.columns) {
      const hsize_t n = col.values.size();
      const Handle space(H5Screate_simple(1, &n, nullptr), H5Sclose);
      const hid_t file_type = col.integer ? H5T_STD_I64LE : long_double ? H5T_NATIVE_LDOUBLE : H5T_IEEE_F64LE;
      const Handle ds(H5Dcreate2(where, col.name.c_str(), file_type, space.id, H5P_DEFAULT, dcpl.id, H5P_DEFAULT), H5Dclose);
      if (!ds.ok()) fail(fmt::format("cannot create the dataset '{}'", joined(group.empty() ? "/" : group, col.name)));
      herr_t rc;
      if (col.integer) {
        std::vector<long long> v(col.values.begin(), col.values.end());
        rc = H5Dwrite(ds.id, H5T_NATIVE_LLONG, H5S_ALL, H5S_ALL, H5P_DEFAULT, v.data());
      } else {
        // x87's 80-bit long double in 12 or 16 bytes: the bytes beyond the 10 it uses are whatever
        // memory held; zeroed, so that the file's bytes are the values' alone.
        std::vector<unsigned char> bytes(col.values.size() * sizeof(long double), 0);
        for (std::size_t k = 0; k < col.values.size(); ++k)
          std::memcpy(bytes.data() + k * sizeof(long double), &col.values[k], LDBL_MANT_DIG == 64 ? 10 : sizeof(long double));
        rc = H5Dwrite(ds.id, H5T_NATIVE_LDOUBLE, H5S_ALL, H5S_ALL, H5P_DEFAULT, bytes.data());
      }
      if (rc < 0) fail(fmt::format("cannot write the dataset '{}'", col.name));
    }
    g.reset();
    if (H5Fflush(file.id, H5F_SCOPE_GLOBAL) < 0) fail("cannot write the file");
  }
  std::error_code ec;
  std::filesystem::rename(tmp, target, ec);
  if (ec) fail("cannot move the written file into place: " + ec.message());
}

}  // namespace mfv
