// One scheme on one particle set, as `mfverify eval` and the Python module's eval see it: the
// options as text (what a command line gives), checked with the messages the command prints.
#pragma once

#include "mfv/particles/particle_set.hpp"
#include "mfv/schemes/scheme.hpp"
#include "mfv/verify/ranks/ranks.hpp"

#include <string>

namespace mfv::verify {

struct EvalSpec {
  std::string source;     ///< the particles in messages (their file)
  std::string scheme;     ///< its name (rsph with an order already joined: rsph2)
  std::string kernel;
  std::string h;          ///< a number, or "per-particle" (the set's h column)
  std::string h_mode;     ///< with per-particle h: gather (default), scatter, mean, average
  std::string op = "derivatives";
  std::string field = "f";  ///< the field column; comma-separated components for divergence and curl
  std::string targets = "all";  ///< "all" or 0-based particle indices, comma-separated
  std::string interface;  ///< an interface file (sides from it, visibility), or empty
  bool override_sides = false;  ///< the interface's sides replace a disagreeing side column
  std::string periodic;   ///< AXIS=LO:HI,... (empty: none)
  std::string fallback = "none";  ///< none or lower-order
  std::string cond_max;   ///< empty: the scalar's default
  /// Evaluate part `share` (0-based) of `shares` contiguous parts of the targets alone: a rank's
  /// share (the parts in order are the targets). A share without targets evaluates none.
  std::size_t share = 0, shares = 1;
};

/// The scheme's values and diagnostics at the targets (for an operator, its columns: the
/// evaluations of the components combined). Scalar double evaluates the built-ins in double (a
/// user's scheme computes in its own arithmetic: refused). InputError for every bad option or
/// input, naming the option ("option --h-mode: ...") or the source.
template <int Dim, typename Scalar>
Evaluation<Dim, Scalar> evaluate_particles(const EvalSpec& spec, ParticleSet<Dim, Scalar> particles);

/// Collective over `ranks`, each holding the whole particle set: each evaluates its share of the
/// targets (EvalSpec::share), and every rank returns the whole evaluation, the same bits as on one
/// rank (a particle's values depend on its neighbours alone, its list on the positions alone).
template <int Dim, typename Scalar>
Evaluation<Dim, Scalar> evaluate_particles(const EvalSpec& spec, ParticleSet<Dim, Scalar> particles, const Ranks& ranks);

}  // namespace mfv::verify
