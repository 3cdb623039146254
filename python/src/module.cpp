// _mfverify: the extension of the Python package mfverify (python/mfverify/__init__.py says what
// it offers). A Python callable is an in-process scheme of the registry (ExternalSpec::in_process):
// it gets every check an external scheme gets, without a process per field.
//
// The GIL: held while Python runs (the callable, the conversions), released while the runner
// works, so that the runner's threads can call the callable (each call takes the GIL).
// KeyboardInterrupt: raised in the callable, or pending when a case starts, it ends the run and
// is raised again by check().
#include "mfv/core/error.hpp"
#include "mfv/core/file.hpp"
#include "mfv/particle_files/particle_file.hpp"
#include "mfv/particles/csv.hpp"
#include "mfv/verify/checks/convergence.hpp"
#include "mfv/verify/evaluation/evaluation.hpp"
#include "mfv/verify/reports/compare.hpp"
#include "mfv/verify/reports/results.hpp"
#include "mfv/verify/runner/runner.hpp"
#include "mfv/verify/schemes/external.hpp"
#include "mfv/verify/schemes/registry.hpp"
#include "mfv/verify/suite/suite.hpp"

#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include <fmt/format.h>

#include <algorithm>
#include <atomic>
#include <memory>
#include <mutex>
#include <optional>
#include <string>
#include <vector>

#include <omp.h>

namespace py = pybind11;
using namespace mfv;
using namespace mfv::verify;

namespace {

/// Thrown through the runner when the user interrupted the run.
struct Interrupted {};

/// "ValueError: text (at file.py:12, in scheme)": the exception and the last frame of its
/// traceback, what a user needs to find the line.
std::string python_error(const py::error_already_set& e) {
  std::string text = py::str(e.type().attr("__name__")).cast<std::string>();
  const std::string said = py::str(e.value()).cast<std::string>();
  if (!said.empty()) text += ": " + said;
  if (e.trace()) {
    const py::list frames = py::module_::import("traceback").attr("extract_tb")(e.trace());
    if (!frames.empty()) {
      const py::object last = frames[frames.size() - 1];
      text += fmt::format(" (at {}:{}, in {})", py::str(last.attr("filename")).cast<std::string>(),
                          last.attr("lineno").cast<long>(), py::str(last.attr("name")).cast<std::string>());
    }
  }
  return text;
}

/// What the callable receives: a types.SimpleNamespace of the call's arrays (docs/python.md).
py::object particles_of(const InProcessCall& c) {
  const auto n = static_cast<py::ssize_t>(c.n), d = static_cast<py::ssize_t>(c.dimension);
  py::array_t<double> x({n, d});
  std::copy(c.x.begin(), c.x.end(), x.mutable_data());
  const auto vector = [](const auto& v) {
    using T = typename std::decay_t<decltype(v)>::value_type;
    py::array_t<std::conditional_t<std::is_same_v<T, int>, std::int64_t, T>> a(static_cast<py::ssize_t>(v.size()));
    std::copy(v.begin(), v.end(), a.mutable_data());
    return a;
  };
  py::dict kw;
  kw["x"] = x;
  kw["volume"] = vector(c.volume);
  kw["side"] = vector(c.side);
  kw["kind"] = c.wall.empty() ? py::object(py::none()) : py::object(vector(c.wall));
  kw["h"] = c.h.empty() ? py::object(py::float_(c.h_uniform)) : py::object(vector(c.h));
  kw["h_mode"] = c.h.empty() ? py::object(py::none()) : py::object(py::str(c.h_mode));
  kw["kernel"] = c.kernel;
  kw["dimension"] = c.dimension;
  kw["outputs"] = c.outputs;
  kw["f"] = vector(c.f);
  if (c.prior.empty()) {
    kw["prior"] = py::none();
  } else {
    py::array_t<double> prior({n, d});
    std::copy(c.prior.begin(), c.prior.end(), prior.mutable_data());
    kw["prior"] = prior;
  }
  kw["what"] = c.what;
  return py::module_::import("types").attr("SimpleNamespace")(**kw);
}

/// A 1-D array of n numbers read exactly: float64 or longdouble, and integers when `integers`
/// (through double: exact up to 2^53). `what` names it in messages ("'d_x'").
std::vector<Real> real_array(const py::handle value, const std::string& what, std::size_t n, bool integers = false) {
  const py::array a = py::array::ensure(value);
  if (!a) throw InputError(fmt::format("{}: {} is not an array", what, py::str(py::type::of(value)).cast<std::string>()));
  const py::dtype dt = a.dtype();
  const bool f64 = dt.is(py::dtype::of<double>()), f80 = dt.is(py::dtype::of<long double>());
  const bool whole = integers && (dt.kind() == 'i' || dt.kind() == 'u');
  if (!f64 && !f80 && !whole)
    throw InputError(fmt::format("{}: dtype {} (expected float64 or longdouble{})", what, py::str(py::handle(dt)).cast<std::string>(),
                                 integers ? ", or integers" : ""));
  if (a.ndim() != 1 || static_cast<std::size_t>(a.shape(0)) != n) {
    std::string shape;
    for (py::ssize_t k = 0; k < a.ndim(); ++k) shape += (k ? ", " : "") + std::to_string(a.shape(k));
    throw InputError(fmt::format("{}: shape ({}{}), expected ({},)", what, shape, a.ndim() == 1 ? "," : "", n));
  }
  std::vector<Real> out(n);
  if (f80) {
    const auto v = py::array_t<long double>::ensure(a).unchecked<1>();
    for (std::size_t i = 0; i < n; ++i) out[i] = static_cast<Real>(v(static_cast<py::ssize_t>(i)));
  } else {
    const auto v = py::array_t<double, py::array::forcecast>::ensure(a).unchecked<1>();
    for (std::size_t i = 0; i < n; ++i) out[i] = static_cast<Real>(v(static_cast<py::ssize_t>(i)));
  }
  return out;
}

/// The callable's result as the protocol's values: a dict with an array per output, optionally
/// "status" (ok, singular, ill-conditioned per particle) and "cond".
ExternalValues values_of(const py::handle result, const InProcessCall& c) {
  if (!py::isinstance<py::dict>(result))
    throw InputError(fmt::format("returned {}, expected a dict of output name -> array (outputs {})",
                                 py::str(py::type::of(result)).cast<std::string>(), fmt::join(c.outputs, ", ")));
  const py::dict d = py::reinterpret_borrow<py::dict>(result);
  ExternalValues v;
  v.values.assign(c.n, std::vector<Real>(c.outputs.size()));
  for (std::size_t o = 0; o < c.outputs.size(); ++o) {
    if (!d.contains(c.outputs[o])) {
      std::vector<std::string> keys;
      for (const auto& [k, _] : d) keys.push_back(py::str(k).cast<std::string>());
      throw InputError(fmt::format("no output '{}' in what it returned (keys: {})", c.outputs[o], fmt::join(keys, ", ")));
    }
    const auto col = real_array(d[py::str(c.outputs[o])], "'" + c.outputs[o] + "'", c.n);
    for (std::size_t i = 0; i < c.n; ++i) v.values[i][o] = col[i];
  }
  v.cond = d.contains("cond") && !d["cond"].is_none() ? real_array(d["cond"], "'cond'", c.n) : std::vector<Real>(c.n, Real(1));
  v.status.assign(c.n, SolveStatus::ok);
  if (d.contains("status") && !d["status"].is_none()) {
    const py::sequence st = py::reinterpret_borrow<py::sequence>(d["status"]);
    if (static_cast<std::size_t>(py::len(st)) != c.n)
      throw InputError(fmt::format("'status': {} entries for {} particles", py::len(st), c.n));
    for (std::size_t i = 0; i < c.n; ++i) {
      const std::string s = py::str(st[i]).cast<std::string>();
      if (s == "ok") v.status[i] = SolveStatus::ok;
      else if (s == "singular") v.status[i] = SolveStatus::singular;
      else if (s == "ill-conditioned") v.status[i] = SolveStatus::ill_conditioned;
      else throw InputError(fmt::format("'status' at particle {}: '{}' is not ok, singular or ill-conditioned", i, s));
    }
  }
  return v;
}

/// The in-process scheme of a callable. The callable is released under the GIL.
/// Unless `concurrent`, one call at a time (check() then also runs the runner on one thread, the
/// caller's: Python code is seldom written to be entered by two threads at once even under the
/// GIL, which it releases in I/O and C extensions, and some extensions crash off the thread that
/// imported them, PySPH's compiled equations among them). The lock is taken before the GIL, so
/// that a waiting thread holds neither.
std::function<ExternalValues(const InProcessCall&)> scheme_of(py::object fn, std::shared_ptr<std::atomic<bool>> interrupted,
                                                             bool concurrent) {
  auto held = std::shared_ptr<py::object>(new py::object(std::move(fn)), [](py::object* o) {
    py::gil_scoped_acquire gil;
    delete o;
  });
  auto one_at_a_time = std::make_shared<std::mutex>();
  return [held, interrupted, concurrent, one_at_a_time](const InProcessCall& c) {
    std::unique_lock<std::mutex> lock(*one_at_a_time, std::defer_lock);
    if (!concurrent) lock.lock();
    py::gil_scoped_acquire gil;
    // (Checked under the GIL: a thread that waited for it while another was interrupted stops.)
    if (*interrupted) throw InputError("not called: the run was interrupted (KeyboardInterrupt)");
    try {
      const py::object result = (*held)(particles_of(c));
      return values_of(result, c);
    } catch (py::error_already_set& e) {
      if (e.matches(PyExc_KeyboardInterrupt)) {
        *interrupted = true;
        throw InputError("interrupted (KeyboardInterrupt)");
      }
      throw InputError(python_error(e));
    }
  };
}

std::vector<std::string> strings_of(const py::object& o, const char* what) {
  if (o.is_none()) return {};
  if (py::isinstance<py::str>(o)) return {o.cast<std::string>()};
  try {
    return o.cast<std::vector<std::string>>();
  } catch (const py::cast_error&) {
    throw InputError(std::string(what) + ": expected a string or a list of strings");
  }
}

py::dict check_dict(const RunResult& r, const CheckResult& c) {
  py::dict d;
  d["id"] = c.id;
  d["type"] = c.type;
  d["status"] = to_string(c.status);
  d["case"] = c.case_name;
  d["kernel"] = c.kernel;
  d["scheme"] = c.scheme;
  d["dimension"] = c.dimension;
  d["class"] = c.particle_class;
  d["derivative"] = c.derivative;
  d["claimed"] = c.claimed;
  d["achieved"] = c.achieved;
  d["worst_ratio"] = c.worst_ratio;
  d["fails_the_run"] = r.fails_the_run(c);
  d["message"] = c.message;
  return d;
}

bool failing(const RunResult& r, const CheckResult& c) {
  return c.status == CheckStatus::fail || c.status == CheckStatus::error || r.fails_the_run(c);
}

/// Throws Interrupted when the callable saw a KeyboardInterrupt (the flag) or a Ctrl-C is pending
/// (taking the GIL to ask Python's signal handlers, which then set the flag).
void stop_if_interrupted(std::atomic<bool>& interrupted) {
  if (interrupted) throw Interrupted{};
  py::gil_scoped_acquire gil;
  if (PyErr_CheckSignals() != 0) {  // a Ctrl-C while C++ ran: Python's handler raised it
    PyErr_Clear();
    interrupted = true;
    throw Interrupted{};
  }
}

/// A callable in the registry for the life of this object: an in-process scheme named `name`
/// with the claims (a callable of an earlier call under the same name is replaced).
struct Registered {
  std::string name;
  std::shared_ptr<std::atomic<bool>> interrupted = std::make_shared<std::atomic<bool>>(false);

  Registered(py::object scheme, const std::vector<int>& claims, const py::object& dimensions, const std::string& name_,
             const std::string& same_as, bool concurrent)
      : name(name_) {
    if (!PyCallable_Check(scheme.ptr())) throw InputError("scheme: expected a callable scheme(p) -> dict of arrays");
    ExternalSpec spec;
    spec.name = name;
    spec.command = "in-process Python callable " + py::repr(scheme).cast<std::string>();
    spec.claimed_degree = claims;
    spec.same_as = same_as;
    if (!dimensions.is_none()) {
      spec.dimensions = 0;
      for (const int d : dimensions.cast<std::vector<int>>()) {
        if (d < 1 || d > 3) throw InputError(fmt::format("dimensions: {} is not 1, 2 or 3", d));
        spec.dimensions |= 1u << (d - 1);
      }
    }
    spec.in_process = scheme_of(std::move(scheme), interrupted, concurrent);
    unregister_external(name);
    register_external(spec);
  }
  ~Registered() { unregister_external(name); }  // (with the GIL: the callable is released here)
  Registered(const Registered&) = delete;
  Registered& operator=(const Registered&) = delete;
};

/// Runs `work` without the GIL on the runner's OpenMP threads (one unless concurrent), and
/// raises KeyboardInterrupt when the run was interrupted.
template <typename Work>
auto without_gil(const std::atomic<bool>& interrupted, bool concurrent, Work work) {
  struct Threads {
    int before = omp_get_max_threads();
    explicit Threads(bool concurrent) {
      if (!concurrent) omp_set_num_threads(1);
    }
    ~Threads() { omp_set_num_threads(before); }
  } threads(concurrent);
  const auto interrupt = [] {
    PyErr_SetNone(PyExc_KeyboardInterrupt);
    return py::error_already_set();
  };
  decltype(work()) result;
  try {
    py::gil_scoped_release nogil;
    result = work();
  } catch (const Interrupted&) {
    throw interrupt();
  }
  if (interrupted) throw interrupt();
  return result;
}

RunResult check(py::object scheme, const std::vector<int>& claims, const py::object& dimensions, const std::string& suite_path,
                const py::object& filter, const std::string& name, const std::string& same_as, bool concurrent) {
  const Registered reg(std::move(scheme), claims, dimensions, name, same_as, concurrent);
  auto suite = load_suite(suite_path);
  RunOptions options;
  options.filters = strings_of(filter, "filter");
  options.on_case = [&reg](std::size_t, std::size_t, const std::string&) { stop_if_interrupted(*reg.interrupted); };
  adopt_schemes(suite, {name}, false);
  const RunResult result = without_gil(*reg.interrupted, concurrent, [&] { return run_suite(suite, options); });
  if (result.checks.empty()) throw InputError("no check of suite '" + suite.name + "' matches the filter");
  return result;
}

/// What `mfverify converge` prints: the study's tables, then PASS or FAIL and the message per check.
std::string study_text(const StudyResult& r) {
  std::string out = study_markdown(r);
  for (const auto& c : convergence_checks(r))
    out += fmt::format("{} {}\n", c.status == CheckStatus::pass ? "PASS" : "FAIL", c.message);
  return out;
}

/// A refinement study (`mfverify converge`) of a callable, or of a scheme MFVerify knows by name.
StudyResult converge(py::object scheme, const std::vector<int>& claims, ConvergeSpec spec, const std::string& name,
                     const std::string& same_as, bool concurrent) {
  std::optional<Registered> reg;
  if (py::isinstance<py::str>(scheme)) {
    spec.scheme = scheme.cast<std::string>();
  } else {
    if (claims.empty()) throw InputError("claims: a callable's study needs its claims, e.g. [0, 1]");
    reg.emplace(std::move(scheme), claims, py::none(), name, same_as, concurrent);
    spec.scheme = name;
  }
  const Suite suite = converge_suite(spec);
  std::vector<CheckResult> not_applicable;
  const auto studies = convergence_studies(suite, &not_applicable);
  if (studies.empty())
    throw InputError("scheme '" + spec.scheme + "': not applicable: " +
                     (not_applicable.empty() ? std::string("no study") : not_applicable.front().message));
  std::atomic<bool> own_flag{false};
  std::atomic<bool>& interrupted = reg ? *reg->interrupted : own_flag;
  const Progress progress = [&interrupted](int, int, double) { stop_if_interrupted(interrupted); };
  return without_gil(interrupted, concurrent || !reg, [&] { return run_study(studies.front(), progress); });
}

/// A results file of a Result (its JSON read back, as compare reads a file) or a path, for compare.
ResultsFile results_of(const py::object& o, const std::string& what) {
  if (py::isinstance<RunResult>(o)) return parse_results_text(results_json(o.cast<const RunResult&>()), what);
  return read_results_file(py::str(o).cast<std::string>());
}

/// A column of a particles dict: n finite numbers (real_array, integers allowed).
std::vector<Real> column_of(const py::handle value, const std::string& key, std::size_t n) {
  auto out = real_array(value, "particles: '" + key + "'", n, true);
  for (std::size_t i = 0; i < n; ++i)
    if (!std::isfinite(out[i]))
      throw InputError(fmt::format("particles: '{}': particle {}: {} is not a finite number", key, i, static_cast<double>(out[i])));
  return out;
}

/// A particle set from a dict of arrays: "x" (N x d, or N in 1D), "volume", optional "side"
/// (integers), "h", "kind" (0 fluid, 1 wall), every other key a field column.
template <int Dim>
ParticleSet<Dim, Real> particles_from(const py::dict& d, std::size_t n) {
  const py::array x = py::array::ensure(d["x"]);
  ParticleSet<Dim, Real> p;
  p.positions.resize(n);
  for (int a = 0; a < Dim; ++a) {
    const py::object col = x.ndim() == 1 ? py::object(x) : py::object(x[py::make_tuple(py::ellipsis(), a)]);
    const auto v = column_of(col, Dim == 1 ? "x" : fmt::format("x[:, {}]", a), n);
    for (std::size_t i = 0; i < n; ++i) p.positions[i][a] = v[i];
  }
  if (!d.contains("volume")) throw InputError("particles: no 'volume' (each particle's V_j = m_j / rho_j)");
  p.volumes = column_of(d["volume"], "volume", n);
  for (std::size_t i = 0; i < n; ++i)
    if (!(p.volumes[i] > 0)) throw InputError(fmt::format("particles: 'volume': particle {}: {} is not positive", i, static_cast<double>(p.volumes[i])));
  p.sides.assign(n, 0);
  if (d.contains("side")) {
    const auto v = column_of(d["side"], "side", n);
    for (std::size_t i = 0; i < n; ++i) {
      if (v[i] != std::floor(v[i]) || std::fabs(v[i]) > 1e9) throw InputError(fmt::format("particles: 'side': particle {}: not an integer", i));
      p.sides[i] = static_cast<int>(v[i]);
    }
    p.sides_given = true;
  }
  if (d.contains("h")) p.h = column_of(d["h"], "h", n);
  if (d.contains("kind")) {
    const auto v = column_of(d["kind"], "kind", n);
    p.wall.resize(n);
    for (std::size_t i = 0; i < n; ++i) {
      if (v[i] != 0 && v[i] != 1) throw InputError(fmt::format("particles: 'kind': particle {}: 0 (fluid) or 1 (wall)", i));
      p.wall[i] = static_cast<char>(v[i] != 0);
    }
  }
  for (const auto& [k, v] : d) {
    const std::string key = py::str(k).cast<std::string>();
    if (key == "x" || key == "volume" || key == "side" || key == "h" || key == "kind") continue;
    p.set_field(key) = column_of(v, key, n);
  }
  return p;
}

/// An Evaluation as a dict of arrays: index, the value columns (in the scalar: longdouble, or
/// float64 for precision double; NaN where the CSV has an empty cell), n_neighbors, n_same_side,
/// cond, status and, with a fallback chain, fallback.
template <int Dim, typename Scalar>
py::dict dict_of(const Evaluation<Dim, Scalar>& ev) {
  const auto n = static_cast<py::ssize_t>(ev.targets.size());
  py::dict out;
  py::array_t<std::int64_t> index(n), nb(n), same(n);
  py::array_t<Scalar> cond(n);
  py::list status, fallback;
  const bool chain = !ev.fallback_schemes.empty();
  std::vector<py::array_t<Scalar>> cols;
  for (std::size_t c = 0; c < ev.outputs.size(); ++c) cols.emplace_back(n);
  for (std::size_t t = 0; t < ev.targets.size(); ++t) {
    const auto& d = ev.diagnostics[t];
    const std::size_t given = d.fallback > 0 ? ev.fallback_outputs[static_cast<std::size_t>(d.fallback - 1)] : ev.outputs.size();
    const auto k = static_cast<py::ssize_t>(t);
    index.mutable_at(k) = ev.targets[t];
    for (std::size_t c = 0; c < ev.outputs.size(); ++c)
      cols[c].mutable_at(k) = d.status == SolveStatus::ok && c < given ? ev.value(t, c) : std::numeric_limits<Scalar>::quiet_NaN();
    nb.mutable_at(k) = d.n_neighbors;
    same.mutable_at(k) = d.n_same_side;
    cond.mutable_at(k) = d.cond;
    status.append(to_string(d.status));
    if (chain) fallback.append(d.fallback > 0 ? ev.fallback_schemes[static_cast<std::size_t>(d.fallback - 1)] : std::string());
  }
  out["index"] = index;
  for (std::size_t c = 0; c < ev.outputs.size(); ++c) out[py::str(ev.outputs[c].name)] = cols[c];
  out["n_neighbors"] = nb;
  out["n_same_side"] = same;
  out["cond"] = cond;
  out["status"] = status;
  if (chain) out["fallback"] = fallback;
  return out;
}

/// The set in another scalar (double for --precision double: each value rounded once).
template <int Dim, typename Scalar>
ParticleSet<Dim, Scalar> convert(const ParticleSet<Dim, Real>& p) {
  if constexpr (std::is_same_v<Scalar, Real>) {
    return p;
  } else {
    ParticleSet<Dim, Scalar> q;
    for (const auto& x : p.positions) q.positions.push_back(x.template cast<Scalar>());
    for (const Real v : p.volumes) q.volumes.push_back(static_cast<Scalar>(v));
    q.sides = p.sides;
    q.sides_given = p.sides_given;
    for (const Real v : p.h) q.h.push_back(static_cast<Scalar>(v));
    q.wall = p.wall;
    for (std::size_t c = 0; c < p.field_names.size(); ++c) {
      auto& col = q.set_field(p.field_names[c]);  // (n zeros: the positions are in)
      for (std::size_t j = 0; j < col.size(); ++j) col[j] = static_cast<Scalar>(p.fields[c][j]);
    }
    return q;
  }
}

template <typename Scalar>
py::dict eval_in(const EvalSpec& spec, const py::object& particles, const std::string& h5_group) {
  if (py::isinstance<py::dict>(particles)) {
    const py::dict d = py::reinterpret_borrow<py::dict>(particles);
    if (!d.contains("x")) throw InputError("particles: no 'x' (the positions, N x d)");
    const py::array x = py::array::ensure(d["x"]);
    if (!x || x.ndim() < 1 || x.ndim() > 2 || (x.ndim() == 2 && (x.shape(1) < 1 || x.shape(1) > 3)))
      throw InputError("particles: 'x': expected positions of shape (N, d), d = 1, 2 or 3, or (N,) in 1D");
    const auto n = static_cast<std::size_t>(x.shape(0));
    switch (x.ndim() == 1 ? 1 : static_cast<int>(x.shape(1))) {
      case 1: return dict_of(evaluate_particles<1, Scalar>(spec, convert<1, Scalar>(particles_from<1>(d, n))));
      case 2: return dict_of(evaluate_particles<2, Scalar>(spec, convert<2, Scalar>(particles_from<2>(d, n))));
      default: return dict_of(evaluate_particles<3, Scalar>(spec, convert<3, Scalar>(particles_from<3>(d, n))));
    }
  }
  const std::string path = py::str(particles).cast<std::string>();
  return visit_particles<Scalar>(path, ParticleFileOptions{h5_group},
                                 [&](auto particles) { return dict_of(evaluate_particles(spec, std::move(particles))); });
}

}  // namespace

PYBIND11_MODULE(_mfverify, m) {
  m.doc() = "MFVerify's runner for Python schemes (the package mfverify wraps it)";
  m.attr("version") = MFV_VERSION;
  m.attr("source_dir") = MFV_SOURCE_DIR;
  m.attr("installed_datadir") = MFV_INSTALLED_DATADIR;
  py::register_exception<InputError>(m, "InputError", PyExc_ValueError);
  py::register_exception<UnsupportedError>(m, "UnsupportedError", PyExc_ValueError);

  py::class_<RunResult>(m, "Result", "The checks of a run: passed, counts, failures, checks; str() is the console summary")
      .def_property_readonly("passed", [](const RunResult& r) { return exit_code(r) == 0; })
      .def_property_readonly("exit_code", [](const RunResult& r) { return exit_code(r); })
      .def_property_readonly("suite", [](const RunResult& r) { return r.suite_name; })
      .def_property_readonly("seconds", [](const RunResult& r) { return r.seconds; })
      .def_property_readonly("counts",
                             [](const RunResult& r) {
                               py::dict d;
                               for (const auto s : {CheckStatus::pass, CheckStatus::fail, CheckStatus::error, CheckStatus::skipped})
                                 d[to_string(s)] = r.count(s);
                               return d;
                             })
      .def_property_readonly("checks",
                             [](const RunResult& r) {
                               py::list l;
                               for (const auto& c : r.checks) l.append(check_dict(r, c));
                               return l;
                             })
      .def_property_readonly("failures",
                             [](const RunResult& r) {
                               py::list l;
                               for (const auto& c : r.checks)
                                 if (failing(r, c)) l.append(check_dict(r, c));
                               return l;
                             })
      .def("summary", [](const RunResult& r, bool with_time) { return console_summary(r, with_time); }, py::arg("with_time") = true)
      .def("json", [](const RunResult& r) { return results_json(r); }, "every check as JSON (mfverify run --json's format)")
      .def("__str__", [](const RunResult& r) { return console_summary(r); })
      .def("__repr__", [](const RunResult& r) {
        return fmt::format("<mfverify.Result of suite '{}': {} checks, {} pass, {} fail, {} error, {} skipped>", r.suite_name,
                           r.checks.size(), r.count(CheckStatus::pass), r.count(CheckStatus::fail), r.count(CheckStatus::error),
                           r.count(CheckStatus::skipped));
      });

  m.def(
      "_eval",
      [](const py::object& particles, const EvalSpec& spec, const std::string& precision, const std::string& h5_group) {
        if (precision == "double") return eval_in<double>(spec, particles, h5_group);
        if (precision != "long-double") throw InputError("precision: expected long-double or double, got '" + precision + "'");
        return eval_in<Real>(spec, particles, h5_group);
      },
      py::arg("particles"), py::arg("spec"), py::arg("precision"), py::arg("h5_group"));
  py::class_<EvalSpec>(m, "_EvalSpec")
      .def(py::init<>())
      .def_readwrite("source", &EvalSpec::source)
      .def_readwrite("scheme", &EvalSpec::scheme)
      .def_readwrite("kernel", &EvalSpec::kernel)
      .def_readwrite("h", &EvalSpec::h)
      .def_readwrite("h_mode", &EvalSpec::h_mode)
      .def_readwrite("op", &EvalSpec::op)
      .def_readwrite("field", &EvalSpec::field)
      .def_readwrite("targets", &EvalSpec::targets)
      .def_readwrite("interface", &EvalSpec::interface)
      .def_readwrite("override_sides", &EvalSpec::override_sides)
      .def_readwrite("periodic", &EvalSpec::periodic)
      .def_readwrite("fallback", &EvalSpec::fallback)
      .def_readwrite("cond_max", &EvalSpec::cond_max);
  m.def("_check", &check, py::arg("scheme"), py::arg("claims"), py::arg("dimensions"), py::arg("suite"), py::arg("filter"),
        py::arg("name"), py::arg("same_as"), py::arg("concurrent"));

  py::class_<ConvergeSpec>(m, "_ConvergeSpec")
      .def(py::init<>())
      .def_readwrite("dim", &ConvergeSpec::dim)
      .def_readwrite("count", &ConvergeSpec::count)
      .def_readwrite("levels", &ConvergeSpec::levels)
      .def_readwrite("kernel", &ConvergeSpec::kernel)
      .def_readwrite("field", &ConvergeSpec::field)
      .def_readwrite("split_x", &ConvergeSpec::split_x)
      .def_readwrite("dx", &ConvergeSpec::dx)
      .def_readwrite("periodic", &ConvergeSpec::periodic)
      .def_readwrite("op", &ConvergeSpec::op)
      .def_readwrite("h_mode", &ConvergeSpec::h_mode)
      .def_readwrite("side_field", &ConvergeSpec::side_field)
      .def_readwrite("component", &ConvergeSpec::component)
      .def_readwrite("perturb", &ConvergeSpec::perturb)
      .def_readwrite("support_over_dx", &ConvergeSpec::support_over_dx)
      .def_readwrite("band", &ConvergeSpec::band)
      .def_readwrite("grading", &ConvergeSpec::grading)
      .def_readwrite("seed", &ConvergeSpec::seed)
      .def_readwrite("fixed_h", &ConvergeSpec::fixed_h);
  py::class_<StudyResult>(m, "Study", "A refinement study: passed, checks, levels, orders; str() is the command's tables and verdicts")
      .def_property_readonly("passed",
                             [](const StudyResult& r) {
                               const auto checks = convergence_checks(r);
                               return std::all_of(checks.begin(), checks.end(), [](const CheckResult& c) { return c.status == CheckStatus::pass; });
                             })
      .def_property_readonly("checks",
                             [](const StudyResult& r) {
                               py::list l;
                               for (const auto& c : convergence_checks(r)) l.append(check_dict(RunResult{}, c));
                               return l;
                             })
      .def_property_readonly("outputs", [](const StudyResult& r) { return r.outputs; })
      .def_property_readonly("levels",
                             [](const StudyResult& r) {
                               py::list l;
                               for (const auto& lv : r.levels) {
                                 py::dict d, norms;
                                 d["dx"] = lv.dx;
                                 d["h"] = lv.h;
                                 d["particles"] = lv.n_particles;
                                 d["seconds"] = lv.seconds;
                                 for (const auto& [cls, per_output] : lv.norms) {
                                   py::dict by_output;
                                   for (std::size_t o = 0; o < per_output.size() && o < r.outputs.size(); ++o) {
                                     const auto& n = per_output[o];
                                     py::dict e;
                                     e["linf"] = n.linf;
                                     e["l1"] = n.l1;
                                     e["l2"] = n.l2;
                                     e["floor"] = n.floor;
                                     e["particles"] = n.particles;
                                     e["not_evaluated"] = n.not_evaluated;
                                     by_output[py::str(r.outputs[o])] = e;
                                   }
                                   norms[py::str(to_string(cls))] = by_output;
                                 }
                                 d["norms"] = norms;
                                 l.append(d);
                               }
                               return l;
                             })
      .def_property_readonly("orders",
                             [](const StudyResult& r) {
                               py::dict out;
                               for (const auto& [cls, fits] : r.orders) {
                                 py::dict by_output;
                                 for (std::size_t o = 0; o < fits.size() && o < r.outputs.size(); ++o) {
                                   const auto& f = fits[o];
                                   py::dict e;
                                   e["observed"] = f.least_squares;
                                   e["observed_linf"] = f.least_squares_linf;
                                   e["pairwise"] = f.pairwise;
                                   e["expected"] = f.expected;
                                   e["two_sided"] = f.two_sided;
                                   e["within_band"] = f.within_band;
                                   e["levels_used"] = py::make_tuple(f.first_level, f.first_level + f.n_used - 1);
                                   by_output[py::str(r.outputs[o])] = e;
                                 }
                                 out[py::str(to_string(cls))] = by_output;
                               }
                               return out;
                             })
      .def("__str__", [](const StudyResult& r) { return study_text(r); })
      .def("__repr__", [](const StudyResult& r) {
        return fmt::format("<mfverify.Study of {}: {} levels, {} checks>", study_label(r.spec), r.levels.size(), convergence_checks(r).size());
      });
  m.def("_converge", &converge, py::arg("scheme"), py::arg("claims"), py::arg("spec"), py::arg("name"), py::arg("same_as"),
        py::arg("concurrent"));

  py::class_<Comparison>(m, "Comparison", "What changed between two runs (mfverify compare)")
      .def_property_readonly("worse", &Comparison::worse)
      .def_property_readonly("drifted", &Comparison::drifted)
      .def_property_readonly("summary", [](const Comparison& c) { return comparison_summary(c); })
      .def_property_readonly("changes", [](const Comparison& c) {
        py::list l;
        for (const auto& x : c.changes) l.append(py::make_tuple(to_string(x.kind), x.id, x.base, x.head));
        return l;
      });
  m.def(
      "_compare",
      [](const py::object& base, const py::object& head, const std::string& policy_path, double drift) {
        auto policy = read_compare_policy(policy_path);
        if (drift > 0) {
          if (!(drift > 1)) throw InputError(fmt::format("drift: a factor above 1, got {}", drift));
          policy.drift = drift;
        }
        const auto b = results_of(base, "base"), h = results_of(head, "head");
        const auto c = compare_results(b, h, policy);
        return py::make_tuple(c, comparison_text(c, b, h, policy), comparison_markdown(c, b, h, policy));
      },
      py::arg("base"), py::arg("head"), py::arg("policy"), py::arg("drift"));
}
