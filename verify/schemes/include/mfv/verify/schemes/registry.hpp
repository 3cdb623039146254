// Where the runner finds a scheme by name: the built-in schemes, the canaries, and the schemes
// of loaded plugins (shared libraries speaking the C ABI of mfv/schemes/plugin.h).
#pragma once

#include "mfv/core/types.hpp"
#include "mfv/schemes/operator.hpp"
#include "mfv/schemes/plugin.h"
#include "mfv/schemes/scheme.hpp"
#include "mfv/verify/schemes/external.hpp"

#include <functional>
#include <limits>
#include <memory>
#include <optional>
#include <string>
#include <vector>

namespace mfv::verify {

struct LoadedPlugin {
  std::string path, name;
  std::vector<std::string> schemes;
};

/// Loads a plugin and registers its schemes. InputError naming the file when it cannot be
/// opened (the loader's message), lacks the entry point mfv_plugin_entry, was built for another
/// ABI version, or its table is invalid (no name, a name taken by a built-in or another plugin,
/// no dimension, orders out of range, no evaluate function). Loading the same file twice is a
/// no-op.
LoadedPlugin load_plugin(const std::string& path);

/// Registers a scheme table directly (what load_plugin does after dlopen); for tests and for
/// programs that link their schemes in. `origin` names it in messages.
LoadedPlugin register_plugin(const mfv_plugin_v1* table, const std::string& origin);
/// A version 2 table (operator outputs, conservation claims); register_plugin of a version 1
/// pointer whose abi_version says 2 comes here.
LoadedPlugin register_plugin(const mfv_plugin_v2* table, const std::string& origin);

/// Registers an external (subprocess) scheme. InputError for a name taken by a built-in or
/// another loaded scheme, an empty command, no dimension or claims out of range.
void register_external(const ExternalSpec& spec);

/// Forgets an external or in-process scheme (a Python module's check registers its callable for
/// the run and removes it after). Unknown names are ignored.
void unregister_external(const std::string& name);

/// The external scheme of that name, or nullptr.
const ExternalSpec* find_external(const std::string& name);

/// The built-in scheme a loaded (plugin or external) scheme claims to equal; empty if none.
std::string same_as_of(const std::string& name);

/// A scheme written in C++ against mfv/schemes/scheme.hpp (the C++ route; plugins are the C
/// route): one factory per dimension it supports (leave the others empty).
struct SchemeFactory {
  std::function<std::unique_ptr<Scheme<1, Real>>()> d1;
  std::function<std::unique_ptr<Scheme<2, Real>>()> d2;
  std::function<std::unique_ptr<Scheme<3, Real>>()> d3;
  double epsilon = static_cast<double>(std::numeric_limits<Real>::epsilon());  ///< of its arithmetic
  std::string same_as;  ///< a built-in scheme it claims to equal (may be empty)
};

/// Registers a C++ scheme under `name` (which its Scheme::name() must return); from then on it
/// is known to suites, `adopt_schemes` and the runner like any other. InputError for a name taken
/// by a built-in or a loaded scheme, no factory, or a same_as that is not a built-in.
void register_scheme(const std::string& name, SchemeFactory factory);

/// Names of the registered plugin schemes, in registration order.
std::vector<std::string> plugin_scheme_names();

/// Whether a name is known: built-in, canary or plugin scheme.
bool known_scheme(const std::string& name);

/// Whether a name is a user's scheme: loaded from a plugin, registered in C++ or external (not a
/// built-in, not a canary).
bool user_scheme(const std::string& name);

/// A scheme by name for this dimension: built-in, canary or plugin. nullptr for a plugin scheme
/// that does not support the dimension; InputError for an unknown name. An external scheme is
/// returned as a Scheme that declares its outputs and claims but cannot be evaluated per particle
/// (evaluate and weights throw InputError): the runner evaluates it per case, through the
/// subprocess protocol.
template <int Dim>
std::unique_ptr<Scheme<Dim, Real>> find_scheme(const std::string& name);

/// The built-in that computes op when that is not the scheme `name` itself (sph's own Laplacian
/// for the laplacian: separate_operator_scheme); nullptr when the scheme's outputs give op.
template <int Dim>
std::unique_ptr<Scheme<Dim, Real>> separate_operator_scheme(const std::string& name, Operator op);

/// The kernel derivative order a scheme needs in this dimension; nullopt if it does not support
/// the dimension. InputError for an unknown name.
std::optional<int> kernel_order_of(const std::string& name, int dim);

/// What op of the scheme `name` in dim judges: its columns' names and the kernel derivative order
/// of the scheme that computes it (separate_operator_scheme, else `name`). nullopt when the scheme
/// lacks the dimension; UnsupportedError when it does not offer op.
struct OperatorOffer {
  std::vector<std::string> columns;
  int kernel_order = 0;
};
std::optional<OperatorOffer> operator_offer(const std::string& name, int dim, Operator op);

/// The unit round-off of a scheme's arithmetic: that of long double for the built-ins, the
/// declared epsilon for plugin schemes (a scheme computing in double is judged by double's).
double scheme_epsilon(const std::string& name);

}  // namespace mfv::verify
