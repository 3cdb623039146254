#include "mfv/verify/schemes/external.hpp"

#include "mfv/core/error.hpp"
#include "mfv/core/file.hpp"
#include "mfv/core/format.hpp"
#include "mfv/particles/csv.hpp"

#include <fmt/format.h>
#include <signal.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <fcntl.h>

#include <algorithm>
#include <cerrno>
#include <chrono>
#include <cstring>
#include <optional>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <map>
#include <thread>

extern char** environ;

namespace mfv::verify {

namespace {

namespace fs = std::filesystem;

/// A private directory for one call, removed with everything in it when the call ends.
struct TempDir {
  fs::path path;
  TempDir() {
    std::string tmpl = (fs::temp_directory_path() / "mfverify-external-XXXXXX").string();
    if (!mkdtemp(tmpl.data())) throw InputError("cannot create a temporary directory under " + fs::temp_directory_path().string());
    path = tmpl;
  }
  ~TempDir() {
    std::error_code ec;
    fs::remove_all(path, ec);
  }
  TempDir(const TempDir&) = delete;
  TempDir& operator=(const TempDir&) = delete;
};

std::string tail_of(const fs::path& file, std::size_t max_chars) {
  std::error_code ec;
  if (!fs::exists(file, ec)) return {};
  std::string text = read_file(file.string());
  while (!text.empty() && (text.back() == '\n' || text.back() == '\r')) text.pop_back();
  if (text.size() > max_chars) text = "..." + text.substr(text.size() - max_chars);
  return text;
}

struct Finished {
  bool timed_out = false;
  int status = 0;  ///< waitpid status
};

/// Spawns argv in its own process group with stdout and stderr to files; waits at most timeout
/// seconds, then kills the whole group.
Finished spawn_and_wait(const std::vector<std::string>& args, const std::vector<std::string>& extra_env,
                        const fs::path& out_file, const fs::path& err_file, double timeout, const std::string& what) {
  std::vector<char*> argv;
  for (const auto& a : args) argv.push_back(const_cast<char*>(a.c_str()));
  argv.push_back(nullptr);
  std::vector<std::string> env_strings;
  for (char** e = environ; e && *e; ++e) {
    const std::string entry(*e);
    if (entry.rfind("MFV_", 0) != 0) env_strings.push_back(entry);
  }
  env_strings.insert(env_strings.end(), extra_env.begin(), extra_env.end());
  std::vector<char*> envp;
  for (auto& e : env_strings) envp.push_back(e.data());
  envp.push_back(nullptr);

  posix_spawn_file_actions_t actions;
  posix_spawnattr_t attr;
  posix_spawn_file_actions_init(&actions);
  posix_spawnattr_init(&attr);
  posix_spawn_file_actions_addopen(&actions, 0, "/dev/null", O_RDONLY, 0);
  posix_spawn_file_actions_addopen(&actions, 1, out_file.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0600);
  posix_spawn_file_actions_addopen(&actions, 2, err_file.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0600);
  posix_spawnattr_setflags(&attr, POSIX_SPAWN_SETPGROUP);
  posix_spawnattr_setpgroup(&attr, 0);
  pid_t pid = 0;
  const int rc = posix_spawn(&pid, argv[0], &actions, &attr, argv.data(), envp.data());
  posix_spawn_file_actions_destroy(&actions);
  posix_spawnattr_destroy(&attr);
  if (rc != 0) throw InputError(fmt::format("{}: cannot start {}: {}", what, args[0], std::strerror(rc)));

  Finished f;
  const auto start = std::chrono::steady_clock::now();
  auto pause = std::chrono::microseconds(200);
  // Wait without reaping (WNOWAIT): while the leader is an unreaped zombie its process-group id
  // cannot be reused, so the group kill below reaches only what the command left running.
  for (;;) {
    siginfo_t info{};
    const int rc_wait = waitid(P_PID, static_cast<id_t>(pid), &info, WEXITED | WNOHANG | WNOWAIT);
    if (rc_wait == 0 && info.si_pid == pid) break;
    if (rc_wait < 0 && errno != EINTR) throw InputError(fmt::format("{}: waitid failed: {}", what, std::strerror(errno)));
    const double elapsed = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    if (elapsed > timeout) {
      f.timed_out = true;
      break;
    }
    std::this_thread::sleep_for(pause);
    pause = std::min(pause * 2, std::chrono::microseconds(20000));
  }
  kill(-pid, SIGKILL);  // the whole group: on a timeout, and anything the command left running
  while (waitpid(pid, &f.status, 0) < 0 && errno == EINTR) {
  }
  return f;
}

std::vector<std::string_view> split(std::string_view line) {
  std::vector<std::string_view> cells;
  std::size_t start = 0;
  for (;;) {
    const auto comma = line.find(',', start);
    cells.push_back(trim(line.substr(start, comma == std::string_view::npos ? std::string_view::npos : comma - start)));
    if (comma == std::string_view::npos) break;
    start = comma + 1;
  }
  return cells;
}

std::optional<SolveStatus> status_from(std::string_view s) {
  if (s == "ok") return SolveStatus::ok;
  if (s == "singular") return SolveStatus::singular;
  if (s == "ill-conditioned") return SolveStatus::ill_conditioned;
  return std::nullopt;
}

}  // namespace

ExternalValues parse_external_output(const std::string& text, const std::string& source, std::size_t n_particles,
                                     const std::vector<std::string>& outputs) {
  ExternalValues ev;
  ev.values.assign(n_particles, std::vector<Real>(outputs.size(), std::numeric_limits<Real>::quiet_NaN()));
  ev.cond.assign(n_particles, Real(1));
  ev.status.assign(n_particles, SolveStatus::ok);
  std::vector<bool> seen(n_particles, false);
  std::map<std::string, std::size_t> column;
  std::vector<std::string> header;
  long line_no = 0;
  std::size_t start = 0;
  const auto fail = [&](const std::string& what) { throw InputError(fmt::format("{}:{}: {}", source, line_no, what)); };
  check_utf8_text(text, source);  // a UTF-16 file or invalid UTF-8, with line and column
  if (text.find('\0') != std::string::npos) {
    line_no = 1 + std::count(text.begin(), text.begin() + static_cast<long>(text.find('\0')), '\n');
    fail("not a text file (contains NUL bytes)");
  }
  while (start < text.size()) {
    const auto end = text.find('\n', start);
    std::string_view line(text.data() + start, (end == std::string::npos ? text.size() : end) - start);
    start = end == std::string::npos ? text.size() : end + 1;
    ++line_no;
    if (!line.empty() && line.back() == '\r') line.remove_suffix(1);
    if (trim(line).empty() || trim(line).front() == '#') continue;
    const auto cells = split(line);
    if (header.empty()) {
      for (std::size_t c = 0; c < cells.size(); ++c) {
        const std::string name(cells[c]);
        if (name.empty()) fail(fmt::format("header column {} is empty", c + 1));
        if (column.count(name)) fail("header: column '" + name + "' appears twice");
        column[name] = c;
        header.push_back(name);
      }
      for (const std::string need : {"index", "status"})
        if (!column.count(need)) fail("header: no '" + need + "' column (expected the `mfverify eval` format)");
      for (const auto& o : outputs)
        if (!column.count(o)) fail("header: no '" + o + "' column (the scheme declares it as an output)");
      continue;
    }
    if (cells.size() != header.size())
      fail(fmt::format("{} cells, the header has {} columns", cells.size(), header.size()));
    const auto cell = [&](const std::string& name) { return cells[column.at(name)]; };
    const auto index = parse_integer(cell("index"));
    if (!index || *index < 0 || static_cast<std::size_t>(*index) >= n_particles)
      fail(fmt::format("column 'index': '{}' is not a particle row 0..{}", cell("index"), n_particles - 1));
    const auto i = static_cast<std::size_t>(*index);
    if (seen[i]) fail(fmt::format("particle {} appears twice", i));
    seen[i] = true;
    const auto st = status_from(cell("status"));
    if (!st) fail(fmt::format("column 'status': '{}' is not ok, singular or ill-conditioned", cell("status")));
    ev.status[i] = *st;
    if (column.count("cond") && cell("cond") == "inf") {
      // `mfverify eval` writes cond inf for a singular particle: its own format must read back.
      if (*st == SolveStatus::ok) fail("column 'cond': 'inf' with status ok (an infinite condition number is not ok)");
      ev.cond[i] = std::numeric_limits<Real>::infinity();
    } else if (column.count("cond") && !cell("cond").empty()) {
      const auto c = parse_number<Real>(cell("cond"));
      if (!c || std::isnan(*c) || *c < 0) fail(fmt::format("column 'cond': '{}' is not a condition number", cell("cond")));
      ev.cond[i] = std::max(*c, Real(1));
    }
    if (*st != SolveStatus::ok) continue;
    for (std::size_t o = 0; o < outputs.size(); ++o) {
      const auto v = parse_number<Real>(cell(outputs[o]));
      if (!v || !std::isfinite(*v))
        fail(fmt::format("column '{}': '{}' is not a finite number (status ok)", outputs[o], cell(outputs[o])));
      ev.values[i][o] = *v;
    }
  }
  if (header.empty()) {
    line_no = std::max(line_no, 1L);
    fail("empty output (no header)");
  }
  for (std::size_t i = 0; i < n_particles; ++i)
    if (!seen[i]) {
      line_no = std::max(line_no, 1L);
      fail(fmt::format("no row for particle {} (every particle of the input needs one)", i));
    }
  return ev;
}

template <int Dim>
ParticleSet<Dim, Real> protocol_particles(const ParticleSet<Dim, Real>& particles, const std::vector<Real>& f,
                                          const std::vector<Vec<Dim, Real>>* prior) {
  ParticleSet<Dim, Real> p = particles;
  p.field_names.clear();
  p.fields.clear();
  p.set_field("f") = f;
  if (prior) {
    const auto names = prior_gradient_columns<Dim>("f");
    for (int a = 0; a < Dim; ++a) {
      auto& col = p.set_field(names[static_cast<std::size_t>(a)]);
      for (std::size_t j = 0; j < f.size(); ++j) col[j] = (*prior)[j][a];
    }
  }
  p.sides_given = true;
  return p;
}

namespace {

/// The protocol's call of an in-process scheme, and a check of what it returned.
template <int Dim>
ExternalValues call_in_process(const ExternalSpec& spec, const ParticleSet<Dim, Real>& particles, const std::string& kernel,
                               const Smoothing<Real>& h, const std::vector<std::string>& outputs, const std::string& what) {
  InProcessCall call;
  call.dimension = Dim;
  call.n = particles.size();
  call.x.reserve(call.n * Dim);
  for (const auto& p : particles.positions)
    for (int a = 0; a < Dim; ++a) call.x.push_back(static_cast<double>(p[a]));
  for (const Real v : particles.volumes) call.volume.push_back(static_cast<double>(v));
  call.side = particles.sides;
  for (const char w : particles.wall) call.wall.push_back(w != 0);
  if (h.per_particle) {
    for (const Real v : particles.h) call.h.push_back(static_cast<double>(v));
    call.h_mode = to_string(h.mode);
  } else {
    call.h_uniform = static_cast<double>(h.h);
  }
  call.kernel = kernel;
  for (const Real v : particles.field("f")) call.f.push_back(static_cast<double>(v));
  if (spec.needs_prior_gradient) {
    const auto names = prior_gradient_columns<Dim>("f");
    call.prior.assign(call.n * Dim, 0.0);
    for (int a = 0; a < Dim; ++a) {
      const auto& col = particles.field(names[static_cast<std::size_t>(a)]);
      for (std::size_t j = 0; j < call.n; ++j) call.prior[j * Dim + static_cast<std::size_t>(a)] = static_cast<double>(col[j]);
    }
  }
  call.outputs = outputs;
  call.what = what;
  const std::string who = fmt::format("scheme '{}' ({})", spec.name, what);
  ExternalValues v;
  try {
    v = spec.in_process(call);
  } catch (const InputError& e) {
    throw InputError(who + ": " + e.what());
  }
  if (v.values.size() != call.n || v.cond.size() != call.n || v.status.size() != call.n)
    throw InputError(fmt::format("{}: returned values for {} particles, the set has {}", who, v.values.size(), call.n));
  for (std::size_t i = 0; i < call.n; ++i) {
    if (v.values[i].size() != outputs.size())
      throw InputError(fmt::format("{}: particle {}: {} values for the {} outputs", who, i, v.values[i].size(), outputs.size()));
    // cond as the output file's column is read: not negative, not NaN, infinite only when not ok,
    // at least 1.
    if (std::isnan(v.cond[i]) || v.cond[i] < 0)
      throw InputError(fmt::format("{}: particle {}: cond {} is not a condition number", who, i, static_cast<double>(v.cond[i])));
    v.cond[i] = std::max(v.cond[i], Real(1));
    if (v.status[i] != SolveStatus::ok) continue;
    if (!std::isfinite(v.cond[i]))
      throw InputError(fmt::format("{}: particle {}: cond inf with status ok (an infinite condition number is not ok)", who, i));
    for (std::size_t o = 0; o < outputs.size(); ++o)
      if (!std::isfinite(v.values[i][o]))
        throw InputError(fmt::format("{}: output '{}' at particle {}: {} is not a finite number (status ok)", who, outputs[o], i,
                                     static_cast<double>(v.values[i][o])));
  }
  return v;
}

}  // namespace

template <int Dim>
ExternalValues run_external(const ExternalSpec& spec, const ParticleSet<Dim, Real>& particles,
                            const std::string& kernel, const Smoothing<Real>& h, const std::vector<std::string>& outputs,
                            const std::string& what) {
  if (spec.in_process) return call_in_process<Dim>(spec, particles, kernel, h, outputs, what);
  const TempDir dir;
  const fs::path in = dir.path / "particles.csv", out = dir.path / "values.csv", so = dir.path / "stdout.txt",
                 se = dir.path / "stderr.txt";
  {
    std::ofstream f(in);
    f << format_particle_csv(particles);
    if (!f) throw InputError("cannot write " + in.string());
  }
  std::string joined;
  for (const auto& o : outputs) joined += (joined.empty() ? "" : ",") + o;
  // Per-particle h: "--h per-particle --h-mode MODE", the h column in the particle file.
  const std::string hs = h.per_particle ? std::string("per-particle") : format_roundtrip(h.h), dim = std::to_string(Dim);
  std::vector<std::string> args{"/bin/sh", "-c", spec.command + " \"$@\"", "mfverify-external",
                                "--particles", in.string(), "--out", out.string(), "--kernel", kernel,
                                "--h", hs, "--dimension", dim, "--outputs", joined};
  std::vector<std::string> env{"MFV_PROTOCOL=1", "MFV_PARTICLES=" + in.string(), "MFV_OUT=" + out.string(),
                               "MFV_KERNEL=" + kernel, "MFV_H=" + hs, "MFV_DIMENSION=" + dim,
                               "MFV_OUTPUTS=" + joined};
  if (h.per_particle) {
    args.insert(args.end(), {"--h-mode", to_string(h.mode)});
    env.push_back(std::string("MFV_H_MODE=") + to_string(h.mode));
  }
  const std::string who = fmt::format("external scheme '{}' ({})", spec.name, what);
  const auto done = spawn_and_wait(args, env, so, se, spec.timeout, who);
  const std::string err = tail_of(se, 600);
  const std::string err_note = err.empty() ? "" : "; its stderr ends:\n" + err;
  if (done.timed_out)
    throw InputError(fmt::format("{}: did not finish within {} s and was killed (command: {}){}", who, spec.timeout, spec.command,
                                 err_note));
  if (WIFSIGNALED(done.status))
    throw InputError(fmt::format("{}: killed by signal {} (command: {}){}", who, WTERMSIG(done.status), spec.command, err_note));
  if (WIFEXITED(done.status) && WEXITSTATUS(done.status) != 0)
    throw InputError(fmt::format("{}: exited with status {}{} (command: {}){}", who, WEXITSTATUS(done.status),
                                 WEXITSTATUS(done.status) == 127 ? " (command not found)" : "", spec.command, err_note));
  std::error_code ec;
  if (!fs::exists(out, ec))
    throw InputError(fmt::format("{}: exited 0 but wrote no output file (expected the `mfverify eval` CSV at the --out "
                                 "path){}",
                                 who, err_note));
  try {
    return parse_external_output(read_file(out.string()), "output", particles.size(), outputs);
  } catch (const InputError& e) {
    throw InputError(fmt::format("{}: malformed output: {}", who, e.what()));
  }
}

template ParticleSet<1, Real> protocol_particles<1>(const ParticleSet<1, Real>&, const std::vector<Real>&,
                                                   const std::vector<Vec<1, Real>>*);
template ParticleSet<2, Real> protocol_particles<2>(const ParticleSet<2, Real>&, const std::vector<Real>&,
                                                   const std::vector<Vec<2, Real>>*);
template ParticleSet<3, Real> protocol_particles<3>(const ParticleSet<3, Real>&, const std::vector<Real>&,
                                                   const std::vector<Vec<3, Real>>*);
template ExternalValues run_external<1>(const ExternalSpec&, const ParticleSet<1, Real>&, const std::string&, const Smoothing<Real>&,
                                        const std::vector<std::string>&, const std::string&);
template ExternalValues run_external<2>(const ExternalSpec&, const ParticleSet<2, Real>&, const std::string&, const Smoothing<Real>&,
                                        const std::vector<std::string>&, const std::string&);
template ExternalValues run_external<3>(const ExternalSpec&, const ParticleSet<3, Real>&, const std::string&, const Smoothing<Real>&,
                                        const std::vector<std::string>&, const std::string&);

}  // namespace mfv::verify
