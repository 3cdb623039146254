#include "mfv/verify/schemes/registry.hpp"

#include "mfv/core/error.hpp"
#include "mfv/verify/schemes/canaries.hpp"

#include <dlfcn.h>
#include <fmt/format.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <deque>
#include <filesystem>
#include <limits>
#include <mutex>

namespace mfv::verify {

namespace {


struct Registered {
  mfv_scheme_v1 scheme;  ///< copied from the plugin's table (its strings stay in the library)
  std::string name, origin;
  std::vector<std::string> operators;  ///< version 2: the operator outputs after the derivatives
  std::vector<int> operator_claims;
  bool conservative = false;
  std::string adjoint_divergence;
};

std::mutex registry_mutex;
std::deque<Registered>& registry() {  // a deque: references stay valid as schemes are added
  static std::deque<Registered> r;
  return r;
}
struct CppScheme {
  std::string name;
  SchemeFactory factory;
};
std::deque<CppScheme>& cpp_schemes() {
  static std::deque<CppScheme> c;
  return c;
}
const CppScheme* find_cpp(const std::string& name) {
  const std::lock_guard<std::mutex> lock(registry_mutex);
  for (const auto& c : cpp_schemes())
    if (c.name == name) return &c;
  return nullptr;
}

std::deque<ExternalSpec>& externals() {
  static std::deque<ExternalSpec> e;
  return e;
}
std::vector<std::string>& loaded_paths() {
  static std::vector<std::string> p;
  return p;
}

const Registered* find_registered(const std::string& name) {
  const std::lock_guard<std::mutex> lock(registry_mutex);
  for (const auto& r : registry())
    if (r.name == name) return &r;
  return nullptr;
}

const ExternalSpec* find_external_locked(const std::string& name) {
  for (const auto& e : externals())
    if (e.name == name) return &e;
  return nullptr;
}

bool builtin_or_canary(const std::string& name) {
  const auto b = scheme_names();
  const auto c = canary_names();
  return std::find(b.begin(), b.end(), name) != b.end() || std::find(c.begin(), c.end(), name) != c.end();
}

/// A plugin scheme seen through the C++ interface. Weights are probed through evaluate (the
/// field e_k per stencil entry; the prior gradient e_b for schemes that read one): a plugin
/// scheme must be linear in the field, which the reproduction check then tests like any other.
template <int Dim>
class PluginScheme final : public Scheme<Dim, Real> {
 public:
  explicit PluginScheme(const Registered& r) : r_(r) {}
  std::string name() const override { return r_.name; }
  std::vector<Output<Dim>> outputs() const override {
    auto o = r_.scheme.derivative_order < 0 ? std::vector<Output<Dim>>{}
                                            : derivative_outputs<Dim>(taylor_basis<Dim>(r_.scheme.derivative_order));
    for (const auto& name : r_.operators)
      if (name == "lap") o.push_back(laplacian_output<Dim>());
    return o;
  }
  int claimed_degree(const Output<Dim>& a) const override {
    for (std::size_t k = 0; k < r_.operators.size(); ++k)
      if (a.name == r_.operators[k]) return r_.operator_claims[k];
    return r_.scheme.claimed_degree[a.order()];
  }
  bool piecewise_by_side() const override { return r_.scheme.piecewise != 0; }
  int kernel_order() const override { return r_.scheme.kernel_order; }
  bool needs_prior_gradient() const override { return r_.scheme.needs_prior_gradient != 0; }
  bool conservative() const override { return r_.conservative; }
  std::string adjoint_divergence() const override { return r_.adjoint_divergence; }

  Diagnostics<Real> evaluate(const SchemeInput<Dim, Real>& in, std::span<Real> out) const override {
    std::vector<Real> f(in.stencil.size());
    for (std::size_t k = 0; k < f.size(); ++k) f[k] = in.field[in.stencil.j[k]];
    Converted c(in.stencil);
    return call(c, f, in.prior_gradient ? in.prior_gradient->data() : nullptr, out);
  }

  Diagnostics<Real> weights(const Stencil<Dim, Real>& st, Weights<Dim, Real>& w) const override {
    const auto n_out = outputs().size();
    w.reset(n_out, st.size());
    Converted c(st);  // once: the probes differ only in the field
    std::vector<Real> f(st.size(), Real(0)), values(n_out);
    Vec<Dim, Real> zero = Vec<Dim, Real>::Zero();
    const Real* prior = needs_prior_gradient() ? zero.data() : nullptr;
    Diagnostics<Real> worst;
    for (std::size_t k = 0; k < st.size(); ++k) {
      f[k] = 1;
      const auto d = call(c, f, prior, values);
      f[k] = 0;
      worst.cond = std::max(worst.cond, d.cond);
      worst.status = std::max(worst.status, d.status);
      if (d.status != SolveStatus::ok) return worst;
      for (std::size_t o = 0; o < n_out; ++o) w.at(o, k) = values[o];
    }
    if (needs_prior_gradient())
      for (int b = 0; b < Dim; ++b) {
        Vec<Dim, Real> g = Vec<Dim, Real>::Zero();
        g[b] = 1;
        const auto d = call(c, f, g.data(), values);
        worst.status = std::max(worst.status, d.status);
        for (std::size_t o = 0; o < n_out; ++o) w.prior[o * Dim + static_cast<std::size_t>(b)] = values[o];
      }
    return worst;
  }

 private:
  /// The stencil in the ABI's terms: physical offsets, sides, kernel derivatives in physical units.
  struct Converted {
    const Stencil<Dim, Real>& st;
    std::vector<Real> r, kernel;
    std::vector<int> side;
    explicit Converted(const Stencil<Dim, Real>& s) : st(s) {
      const std::size_t n = s.size();
      const auto n_terms = static_cast<std::size_t>(s.n_terms);
      r.resize(n * Dim);
      kernel.resize(n * n_terms);
      side.resize(n);
      const auto tb = taylor_basis<Dim>(s.max_order);
      std::vector<Real> unit(n_terms);
      for (std::size_t t = 0; t < n_terms; ++t) unit[t] = s.normalisation / std::pow(s.h, Dim + degree<Dim>(tb[t]));
      for (std::size_t k = 0; k < n; ++k) {
        for (int a = 0; a < Dim; ++a) r[k * Dim + static_cast<std::size_t>(a)] = s.rho[k][a] * s.h;
        side[k] = s.side.size() == n ? s.side[k] : (s.same_side[k] ? s.side_i : -1);
        for (std::size_t t = 0; t < n_terms; ++t) kernel[k * n_terms + t] = unit[t] * s.psi(k, static_cast<int>(t));
      }
    }
  };

  Diagnostics<Real> call(const Converted& c, const std::vector<Real>& f, const Real* prior, std::span<Real> out) const {
    const auto& st = c.st;
    static_assert(static_cast<int>(HMode::gather) == MFV_H_GATHER && static_cast<int>(HMode::scatter) == MFV_H_SCATTER &&
                  static_cast<int>(HMode::mean) == MFV_H_MEAN && static_cast<int>(HMode::average) == MFV_H_AVERAGE);
    mfv_stencil_v3 full{};
    full.h = st.per_particle ? st.h_j.data() : nullptr;
    full.h_mode = static_cast<int>(st.mode);
    mfv_stencil_v1& in = full.v1;
    in.dim = Dim;
    in.n = static_cast<long>(st.size());
    in.self = static_cast<long>(st.self);
    in.particle = static_cast<long>(st.i);
    in.h = st.h;
    in.side_i = st.side_i;
    in.r = c.r.data();
    in.volume = st.volume.data();
    in.side = c.side.data();
    in.f = f.data();
    in.kernel_order = st.max_order;
    in.n_kernel_terms = st.n_terms;
    in.kernel = c.kernel.data();
    in.prior_gradient = prior;
    std::array<char, 512> message{};
    Real cond = 1;
    std::fill(out.begin(), out.end(), std::numeric_limits<Real>::quiet_NaN());
    const int status = r_.scheme.evaluate(r_.scheme.user, &in, out.data(), &cond, message.data(), message.size());
    message.back() = '\0';
    Diagnostics<Real> d;
    d.cond = std::isfinite(cond) && cond >= 1 ? cond : (std::isnan(cond) ? std::numeric_limits<Real>::infinity() : std::max(cond, Real(1)));
    switch (status) {
      case MFV_STATUS_OK: d.status = SolveStatus::ok; break;
      case MFV_STATUS_SINGULAR: d.status = SolveStatus::singular; break;
      case MFV_STATUS_ILL_CONDITIONED: d.status = SolveStatus::ill_conditioned; break;
      case MFV_STATUS_ERROR:
        throw InputError(fmt::format("plugin scheme '{}' ({}) failed at particle {}: {}", r_.name, r_.origin, st.i,
                                     message.data()[0] ? message.data() : "no message"));
      default:
        throw InputError(fmt::format("plugin scheme '{}' ({}) returned the unknown status {} at particle {}", r_.name, r_.origin,
                                     status, st.i));
    }
    if (d.status == SolveStatus::ok)
      for (const Real v : out)
        if (!std::isfinite(v))
          throw InputError(fmt::format("plugin scheme '{}' ({}) returned a non-finite value with status ok at particle {}", r_.name,
                                       r_.origin, st.i));
    return d;
  }

  const Registered& r_;
};

/// An external scheme seen through the C++ interface: outputs and claims only.
template <int Dim>
class ExternalScheme final : public Scheme<Dim, Real> {
 public:
  explicit ExternalScheme(const ExternalSpec& e) : e_(e) {}
  std::string name() const override { return e_.name; }
  std::vector<Output<Dim>> outputs() const override {
    auto o = e_.claimed_degree.empty() ? std::vector<Output<Dim>>{} : derivative_outputs<Dim>(taylor_basis<Dim>(e_.derivative_order()));
    for (const auto& [name, degree] : e_.operator_claims)
      if (name == "lap") o.push_back(laplacian_output<Dim>());
    return o;
  }
  int claimed_degree(const Output<Dim>& a) const override {
    for (const auto& [name, degree] : e_.operator_claims)
      if (a.name == name) return degree;
    return e_.claimed_degree[static_cast<std::size_t>(a.order())];
  }
  bool piecewise_by_side() const override { return e_.piecewise; }
  int kernel_order() const override { return 0; }
  bool needs_prior_gradient() const override { return e_.needs_prior_gradient; }
  Diagnostics<Real> evaluate(const SchemeInput<Dim, Real>&, std::span<Real>) const override { throw refused(); }
  Diagnostics<Real> weights(const Stencil<Dim, Real>&, Weights<Dim, Real>&) const override { throw refused(); }

 private:
  InputError refused() const {
    return InputError("external scheme '" + e_.name + "' runs as a subprocess per case and field; this check needs it per particle");
  }
  const ExternalSpec& e_;
};

void validate(const mfv_scheme_v1& s, const std::string& origin, int index, bool operators_only = false) {
  const auto bad = [&](const std::string& what) {
    throw InputError(fmt::format("{}: scheme {} of the table{}: {}", origin, index, s.name ? " ('" + std::string(s.name) + "')" : "", what));
  };
  if (!s.name || !*s.name) bad("no name");
  const std::string name(s.name);
  if (builtin_or_canary(name)) bad("the name is taken by a built-in scheme");
  if (find_registered(name) || find_external(name) || find_cpp(name)) bad("the name is taken by another loaded scheme");
  if (s.dimensions == 0 || (s.dimensions & ~7u) != 0) bad(fmt::format("dimensions must be a mask of 1 (1D), 2 (2D), 4 (3D), got {}", s.dimensions));
  if (s.derivative_order < (operators_only ? -1 : 0) || s.derivative_order > 3)
    bad(fmt::format("derivative_order must be {}..3, got {}", operators_only ? "-1" : "0", s.derivative_order));
  if (s.kernel_order < 0 || s.kernel_order > 3) bad(fmt::format("kernel_order must be 0..3, got {}", s.kernel_order));
  for (int m = 0; m <= s.derivative_order; ++m)
    if (s.claimed_degree[m] < -1 || s.claimed_degree[m] > 3)
      bad(fmt::format("claimed_degree[{}] must be -1..3, got {}", m, s.claimed_degree[m]));
  if (!(s.epsilon > 0 && s.epsilon < 1e-3)) bad(fmt::format("epsilon must be the unit round-off of its arithmetic, got {}", s.epsilon));
  if (!s.evaluate) bad("no evaluate function");
  if (s.same_as && *s.same_as && !builtin_or_canary(s.same_as)) bad(fmt::format("same_as: '{}' is not a built-in scheme", s.same_as));
}

}  // namespace

namespace {

/// A version 2 scheme's additions, validated.
Registered registered_v2(const mfv_scheme_v2& s, const std::string& origin, int index) {
  const auto bad = [&](const std::string& what) {
    throw InputError(fmt::format("{}: scheme {} of the table{}: {}", origin, index, s.v1.name ? " ('" + std::string(s.v1.name) + "')" : "", what));
  };
  validate(s.v1, origin, index, s.n_operators > 0);
  Registered r{s.v1, s.v1.name, origin, {}, {}, false, {}};
  if (s.n_operators < 0 || s.n_operators > 1) bad(fmt::format("n_operators must be 0 or 1, got {}", s.n_operators));
  if (s.n_operators > 0 && (!s.operators || !s.operator_claims)) bad("operators or operator_claims missing");
  for (int k = 0; k < s.n_operators; ++k) {
    const std::string name = s.operators[k] ? s.operators[k] : "";
    if (name != "lap") bad(fmt::format("operators[{}]: '{}' is not an operator output (known: lap)", k, name));
    if (s.operator_claims[k] < -1 || s.operator_claims[k] > 3)
      bad(fmt::format("operator_claims[{}] must be -1..3, got {}", k, s.operator_claims[k]));
    r.operators.push_back(name);
    r.operator_claims.push_back(s.operator_claims[k]);
  }
  r.conservative = s.conservative != 0;
  if (s.adjoint_divergence && *s.adjoint_divergence) {
    if (!builtin_or_canary(s.adjoint_divergence))
      bad(fmt::format("adjoint_divergence: '{}' is not a built-in scheme", s.adjoint_divergence));
    r.adjoint_divergence = s.adjoint_divergence;
  }
  return r;
}

LoadedPlugin add_to_registry(std::vector<Registered> schemes, const std::string& origin, const char* name) {
  for (std::size_t k = 0; k < schemes.size(); ++k)
    for (std::size_t j = 0; j < k; ++j)
      if (schemes[j].name == schemes[k].name) throw InputError(fmt::format("{}: scheme name '{}' appears twice", origin, schemes[k].name));
  LoadedPlugin p;
  p.path = origin;
  p.name = name ? name : origin;
  const std::lock_guard<std::mutex> lock(registry_mutex);
  for (auto& r : schemes) {
    p.schemes.push_back(r.name);
    registry().push_back(std::move(r));
  }
  return p;
}

}  // namespace

LoadedPlugin register_plugin(const mfv_plugin_v1* table, const std::string& origin) {
  if (!table) throw InputError(origin + ": mfv_plugin_entry returned no table");
  if (table->abi_version == MFV_PLUGIN_ABI_VERSION_2 || table->abi_version == MFV_PLUGIN_ABI_VERSION_3)
    return register_plugin(reinterpret_cast<const mfv_plugin_v2*>(table), origin);
  if (table->abi_version != MFV_PLUGIN_ABI_VERSION)
    throw InputError(fmt::format("{}: built for plugin ABI version {}, this mfverify speaks versions {}, {} and {} (rebuild the "
                                 "plugin against this MFVerify's mfv/schemes/plugin.h)",
                                 origin, table->abi_version, MFV_PLUGIN_ABI_VERSION, MFV_PLUGIN_ABI_VERSION_2,
                                 MFV_PLUGIN_ABI_VERSION_3));
  if (table->n_schemes <= 0 || !table->schemes) throw InputError(origin + ": the plugin declares no scheme");
  std::vector<Registered> schemes;
  for (int k = 0; k < table->n_schemes; ++k) {
    validate(table->schemes[k], origin, k);
    schemes.push_back({table->schemes[k], table->schemes[k].name, origin, {}, {}, false, {}});
  }
  return add_to_registry(std::move(schemes), origin, table->name);
}

LoadedPlugin register_plugin(const mfv_plugin_v2* table, const std::string& origin) {
  if (!table) throw InputError(origin + ": mfv_plugin_entry returned no table");
  if (table->abi_version != MFV_PLUGIN_ABI_VERSION_2 && table->abi_version != MFV_PLUGIN_ABI_VERSION_3)
    throw InputError(fmt::format("{}: a version 2 table must declare abi_version {} (or {}), got {}", origin, MFV_PLUGIN_ABI_VERSION_2,
                                 MFV_PLUGIN_ABI_VERSION_3, table->abi_version));
  if (table->n_schemes <= 0 || !table->schemes) throw InputError(origin + ": the plugin declares no scheme");
  std::vector<Registered> schemes;
  for (int k = 0; k < table->n_schemes; ++k) schemes.push_back(registered_v2(table->schemes[k], origin, k));
  return add_to_registry(std::move(schemes), origin, table->name);
}

LoadedPlugin load_plugin(const std::string& path) {
  std::error_code ec;
  const std::string canonical = std::filesystem::weakly_canonical(path, ec).string();
  for (const auto& done : loaded_paths())
    if (done == canonical) {
      LoadedPlugin p;
      p.path = path;
      return p;
    }
  if (!std::filesystem::exists(path, ec)) throw InputError(path + ": no such plugin file");
  // RTLD_NOW: a missing symbol of the plugin is reported here, not mid-run. Never unloaded: the
  // registry keeps pointers into the library.
  void* handle = dlopen(canonical.c_str(), RTLD_NOW | RTLD_LOCAL);
  if (!handle) throw InputError(path + ": cannot load the plugin: " + dlerror());
  dlerror();
  void* sym = dlsym(handle, MFV_PLUGIN_ENTRY_SYMBOL);
  const char* err = dlerror();
  if (err || !sym)
    throw InputError(path + ": not an MFVerify plugin: no symbol '" MFV_PLUGIN_ENTRY_SYMBOL "' (declare it extern \"C\")" +
                     (err ? std::string(" (") + err + ")" : std::string()));
  const auto entry = reinterpret_cast<mfv_plugin_entry_fn>(sym);
  auto p = register_plugin(entry(), path);
  loaded_paths().push_back(canonical);
  return p;
}

void register_scheme(const std::string& name, SchemeFactory factory) {
  const auto bad = [&](const std::string& what) { throw InputError("C++ scheme '" + name + "': " + what); };
  if (name.empty()) throw InputError("C++ scheme: no name");
  if (builtin_or_canary(name)) bad("the name is taken by a built-in scheme");
  if (find_registered(name) || find_external(name) || find_cpp(name)) bad("the name is taken by another loaded scheme");
  if (!factory.d1 && !factory.d2 && !factory.d3) bad("no factory for any dimension");
  if (!(factory.epsilon > 0 && factory.epsilon < 1e-3)) bad("epsilon must be the unit round-off of its arithmetic");
  if (!factory.same_as.empty() && !builtin_or_canary(factory.same_as)) bad("same_as: '" + factory.same_as + "' is not a built-in scheme");
  const std::lock_guard<std::mutex> lock(registry_mutex);
  cpp_schemes().push_back({name, std::move(factory)});
}

void register_external(const ExternalSpec& spec) {
  const auto bad = [&](const std::string& what) { throw InputError("external scheme '" + spec.name + "': " + what); };
  if (spec.name.empty()) throw InputError("external scheme: no name (--name)");
  if (builtin_or_canary(spec.name)) bad("the name is taken by a built-in scheme");
  if (find_registered(spec.name) || find_external(spec.name) || find_cpp(spec.name)) bad("the name is taken by another loaded scheme");
  if (spec.command.empty()) bad("no command");
  if (spec.dimensions == 0 || (spec.dimensions & ~7u) != 0) bad("dimensions must be among 1, 2, 3");
  if ((spec.claimed_degree.empty() && spec.operator_claims.empty()) || spec.claimed_degree.size() > 4)
    bad("claims: one degree per derivative order 0..3, e.g. 0,1, and/or an operator's, e.g. lap=0");
  for (const int d : spec.claimed_degree)
    if (d < -1 || d > 3) bad(fmt::format("claims: degrees must be -1..3, got {}", d));
  for (const auto& [name, d] : spec.operator_claims) {
    if (name != "lap") bad(fmt::format("claims: '{}' is not an operator output (known: lap)", name));
    if (d < -1 || d > 3) bad(fmt::format("claims: degrees must be -1..3, got {}", d));
  }
  if (!(spec.epsilon > 0 && spec.epsilon < 1e-3)) bad(fmt::format("epsilon must be the unit round-off of its arithmetic, got {}", spec.epsilon));
  if (!(spec.timeout > 0)) bad("timeout must be positive");
  if (!spec.same_as.empty() && !builtin_or_canary(spec.same_as)) bad("same_as: '" + spec.same_as + "' is not a built-in scheme");
  const std::lock_guard<std::mutex> lock(registry_mutex);
  externals().push_back(spec);
}

void unregister_external(const std::string& name) {
  const std::lock_guard<std::mutex> lock(registry_mutex);
  // Emptied in place, not erased: pointers find_external returned stay valid (an empty name is
  // never found).
  for (auto& e : externals())
    if (!name.empty() && e.name == name) e = ExternalSpec{};
}

const ExternalSpec* find_external(const std::string& name) {
  const std::lock_guard<std::mutex> lock(registry_mutex);
  return find_external_locked(name);
}

std::string same_as_of(const std::string& name) {
  if (const auto* c = find_cpp(name)) return c->factory.same_as;
  if (const auto* e = find_external(name)) return e->same_as;
  if (const auto* r = find_registered(name)) return r->scheme.same_as ? r->scheme.same_as : "";
  return {};
}

std::vector<std::string> plugin_scheme_names() {
  const std::lock_guard<std::mutex> lock(registry_mutex);
  std::vector<std::string> out;
  for (const auto& r : registry()) out.push_back(r.name);
  return out;
}

bool known_scheme(const std::string& name) {
  return builtin_or_canary(name) || find_registered(name) != nullptr || find_external(name) != nullptr || find_cpp(name) != nullptr;
}

bool user_scheme(const std::string& name) {
  return find_registered(name) != nullptr || find_external(name) != nullptr || find_cpp(name) != nullptr;
}

template <int Dim>
std::unique_ptr<Scheme<Dim, Real>> find_scheme(const std::string& name) {
  if (auto c = make_canary<Dim, Real>(name)) return c;
  if (const auto* r = find_registered(name)) {
    if ((r->scheme.dimensions & (1u << (Dim - 1))) == 0) return nullptr;
    return std::make_unique<PluginScheme<Dim>>(*r);
  }
  if (const auto* e = find_external(name)) {
    if ((e->dimensions & (1u << (Dim - 1))) == 0) return nullptr;
    return std::make_unique<ExternalScheme<Dim>>(*e);
  }
  if (const auto* c = find_cpp(name)) {
    const auto& make = [&]() -> const auto& {
      if constexpr (Dim == 1) return c->factory.d1;
      else if constexpr (Dim == 2) return c->factory.d2;
      else return c->factory.d3;
    }();
    if (!make) return nullptr;
    auto s = make();
    if (!s || s->name() != name)
      throw InputError("C++ scheme '" + name + "': its factory made " + (s ? "a scheme named '" + s->name() + "'" : "no scheme"));
    return s;
  }
  return make_scheme<Dim, Real>(name);
}

template <int Dim>
std::unique_ptr<Scheme<Dim, Real>> separate_operator_scheme(const std::string& name, Operator op) {
  if (user_scheme(name) || !mfv::separate_operator_scheme(name, op)) return nullptr;
  return make_operator_scheme<Dim, Real>(name, op);
}

std::optional<int> kernel_order_of(const std::string& name, int dim) {
  switch (dim) {
    case 1: if (const auto s = find_scheme<1>(name)) return s->kernel_order(); break;
    case 2: if (const auto s = find_scheme<2>(name)) return s->kernel_order(); break;
    case 3: if (const auto s = find_scheme<3>(name)) return s->kernel_order(); break;
    default: break;
  }
  return std::nullopt;
}

namespace {

template <int Dim>
std::optional<OperatorOffer> operator_offer_dim(const std::string& name, Operator op) {
  auto scheme = separate_operator_scheme<Dim>(name, op);
  if (!scheme) scheme = find_scheme<Dim>(name);
  if (!scheme) return std::nullopt;
  OperatorOffer offer;
  for (const auto& c : operator_columns<Dim>(name, scheme->outputs(), op)) offer.columns.push_back(c.name);
  offer.kernel_order = scheme->kernel_order();
  return offer;
}

}  // namespace

std::optional<OperatorOffer> operator_offer(const std::string& name, int dim, Operator op) {
  switch (dim) {
    case 1: return operator_offer_dim<1>(name, op);
    case 2: return operator_offer_dim<2>(name, op);
    case 3: return operator_offer_dim<3>(name, op);
    default: return std::nullopt;
  }
}

double scheme_epsilon(const std::string& name) {
  if (const auto* r = find_registered(name)) return r->scheme.epsilon;
  if (const auto* e = find_external(name)) return e->epsilon;
  if (const auto* c = find_cpp(name)) return c->factory.epsilon;
  return static_cast<double>(std::numeric_limits<Real>::epsilon());
}

template std::unique_ptr<Scheme<1, Real>> find_scheme<1>(const std::string&);
template std::unique_ptr<Scheme<2, Real>> find_scheme<2>(const std::string&);
template std::unique_ptr<Scheme<3, Real>> find_scheme<3>(const std::string&);
template std::unique_ptr<Scheme<1, Real>> separate_operator_scheme<1>(const std::string&, Operator);
template std::unique_ptr<Scheme<2, Real>> separate_operator_scheme<2>(const std::string&, Operator);
template std::unique_ptr<Scheme<3, Real>> separate_operator_scheme<3>(const std::string&, Operator);

}  // namespace mfv::verify
