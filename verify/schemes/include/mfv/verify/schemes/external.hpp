// External schemes: a scheme in any language, run as a subprocess per field (docs/external.md).
//
// mfverify writes the case as a particle CSV (docs/formats.md: x[,y,z],volume,side,f and, for
// schemes that read a prior gradient, f_x[,f_y,f_z]), runs
//
//     /bin/sh -c 'COMMAND "$@"' mfverify-external --particles IN.csv --out OUT.csv
//         --kernel NAME --h H --dimension D --outputs value,d_x,...
//
// with the same values in the environment (MFV_PROTOCOL=1, MFV_PARTICLES, MFV_OUT, MFV_KERNEL,
// MFV_H, MFV_DIMENSION, MFV_OUTPUTS), and reads OUT.csv in the format of `mfverify eval`.
//
// An in-process scheme (ExternalSpec::in_process, the Python module's callables) gets the same
// call without the files and the process: the particle file's columns as arrays, and returns the
// values the output file would hold. Everything else (claims, checks, verdicts) is the same.
#pragma once

#include "mfv/core/smoothing.hpp"
#include "mfv/core/types.hpp"
#include "mfv/particles/particle_set.hpp"
#include "mfv/schemes/moment_engine.hpp"

#include <functional>
#include <string>
#include <utility>
#include <vector>

namespace mfv::verify {

struct ExternalValues;

/// One call of an in-process scheme: what the protocol's particle file and arguments carry, in
/// double (what a program reading the file in double sees; the file's 21 digits of a long double
/// round to the same doubles).
struct InProcessCall {
  int dimension = 0;
  std::size_t n = 0;
  std::vector<double> x;       ///< n x dimension, row-major
  std::vector<double> volume;  ///< n
  std::vector<int> side;       ///< n
  std::vector<int> wall;       ///< n: 1 for a wall particle (the file's kind column), 0 fluid; empty without walls
  std::vector<double> h;       ///< n with per-particle h (its mode in h_mode), else empty
  double h_uniform = 0;        ///< the one h, without per-particle h
  std::string h_mode;          ///< gather, scatter, mean or average with per-particle h, else empty
  std::string kernel;
  std::vector<double> f;       ///< n: the field
  std::vector<double> prior;   ///< n x dimension: its prior gradient, for schemes that read one; else empty
  std::vector<std::string> outputs;
  std::string what;            ///< the call in messages: case, kernel, field
};

struct ExternalSpec {
  std::string name;     ///< the scheme's name in the suite and the results
  std::string command;  ///< run by /bin/sh with the protocol's arguments appended
  unsigned dimensions = 7;  ///< bit mask: 1 = 1D, 2 = 2D, 4 = 3D
  std::vector<int> claimed_degree;  ///< per derivative order |a| = 0..size()-1 (empty: no derivatives)
  /// Operator outputs after the derivatives, with their claims: ("lap", degree).
  std::vector<std::pair<std::string, int>> operator_claims;
  bool piecewise = false;           ///< the claims hold for a different polynomial per side
  bool needs_prior_gradient = false;
  double epsilon = 2.220446049250313e-16;  ///< unit round-off of its arithmetic (double's by default)
  double timeout = 60;                     ///< seconds per call
  std::string same_as;                     ///< a built-in scheme it claims to equal (may be empty)
  /// When set, an in-process scheme: called instead of the command (which is then only a label).
  /// It returns a value per particle and output (or a status not ok), or throws InputError
  /// saying what was wrong with the call.
  std::function<ExternalValues(const InProcessCall&)> in_process;
  int derivative_order() const { return static_cast<int>(claimed_degree.size()) - 1; }
};

/// What one call returned, per particle of the case.
struct ExternalValues {
  std::vector<std::vector<Real>> values;  ///< [particle][output]
  std::vector<Real> cond;
  std::vector<SolveStatus> status;
};

/// Runs the command (or calls the in-process scheme) once on a particle set whose field column is "f" (and "f_x", ... when the
/// scheme reads a prior gradient). `what` describes the call in messages (case, kernel, field).
/// InputError when the command cannot start, times out (it is killed with its process group),
/// exits non-zero (with the tail of its stderr), writes no output, or writes output that is
/// malformed (file, line and column named), lacks a particle or a column, or repeats one.
template <int Dim>
ExternalValues run_external(const ExternalSpec& spec, const ParticleSet<Dim, Real>& particles,
                            const std::string& kernel, const Smoothing<Real>& h, const std::vector<std::string>& outputs,
                            const std::string& what);

/// The particle set an external scheme receives: the given set's positions, volumes and sides with
/// one field, "f", and when `prior` is given its prior gradient as f_x[, f_y, f_z]; no other column.
template <int Dim>
ParticleSet<Dim, Real> protocol_particles(const ParticleSet<Dim, Real>& particles, const std::vector<Real>& f,
                                          const std::vector<Vec<Dim, Real>>* prior);

/// Parses an output CSV of the protocol (the `eval` format): one row per particle 0..n-1,
/// columns index, the outputs, ..., cond, status. `source` names it in messages.
ExternalValues parse_external_output(const std::string& text, const std::string& source, std::size_t n_particles,
                                     const std::vector<std::string>& outputs);

}  // namespace mfv::verify
