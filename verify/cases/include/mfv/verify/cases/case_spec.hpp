// What a case is: how its particles are made (a generator or a file), its interface, the kernels
// and smoothing length it is checked with, the classes judged on it; and the test fields that
// reference values are computed for. Plain data: suites (mfv/verify/suite/suite.hpp) read them
// from TOML, `mfverify converge` builds one from its options.
#pragma once

#include "mfv/core/smoothing.hpp"
#include "mfv/core/types.hpp"
#include "mfv/verify/cases/classes.hpp"

#include <array>
#include <cstdint>
#include <map>
#include <optional>
#include <string>
#include <vector>

namespace mfv::verify {

/// An interface (docs/suites.md, "Interfaces"): a half-space n.x >= offset, a sphere, a simple
/// polygon, an open crack polyline or a closed triangle mesh. Regions are closed: inside or on
/// the boundary is side 1, outside side 0.
struct InterfaceSpec {
  std::string type;  ///< halfspace, sphere, polygon, crack, mesh
  std::vector<Real> normal;
  Real offset = 0;
  std::vector<Real> center;
  Real radius = 0;
  std::vector<std::vector<Real>> points;  ///< polygon vertices or crack points
  std::string file;                              ///< mesh (OFF/STL) or polygon vertices (CSV), resolved
  std::optional<bool> visibility;                ///< remove neighbours the interface blocks
  std::string source;                            ///< where it was defined, for messages
  /// The dimension the interface lives in (0: any, for half-spaces and spheres: their vectors').
  int dimension() const;
};

/// A field for reference values: one polynomial everywhere, one per side, or a seed function.
struct FieldSpec {
  std::string everywhere;              ///< polynomial text (fields::Polynomial::parse)
  std::map<int, std::string> by_side;  ///< side -> polynomial text
  std::string seed_function;           ///< e.g. "eq30"
  std::string describe() const;
};

struct CaseSpec {
  std::string name;
  long line = 0;
  int dimension = 0;
  std::string generator;  ///< lattice, circle, seed-fig2, seed-fig4, seed-fig5, seed-fig6, seed-fig8; empty: file
  std::string file;       ///< particle file: CSV, VTK XML or HDF5 (resolved against the suite's directory)
  std::string h5_group = "/";  ///< an HDF5 file's group of datasets
  std::vector<int> count;
  Real dx = 0;
  Real perturbation = 0;  ///< amplitude in units of dx
  std::uint64_t seed = 1;
  Real m = 0, n = 0;      ///< seed-fig2 / seed-fig6 moves
  std::optional<InterfaceSpec> interface;
  bool on_interface = false;     ///< add particles exactly on the interface (vertices, tips, edges)
  Real grading = 1;       ///< lattice: each spacing is `grading` times the previous one
  /// lattice: a sharp grading, the spacing jumping from dx to step dx halfway along x (1: none)
  int step = 1;
  /// lattice: layers (1-3) of wall particles beyond every face not periodic; circle: around it
  int walls = 0;
  Real radius = 0;  ///< circle: a disk (2D) or ball (3D) of this radius centred at 0, spacing dx
  /// The particles renumbered by a random permutation with this seed (mfv::shuffle), after they
  /// are made and before their sides are classified; particle indices then refer to the new numbers.
  std::optional<std::uint64_t> shuffle;
  std::vector<std::string> kernels;
  enum class HRule { absolute, over_dx, support_over_dx } h_rule = HRule::absolute;
  Real h_value = 0;
  /// Per-particle smoothing lengths (docs/suites.md, "Variable smoothing length"): a lattice's
  /// h_j = (h_for(kappa) / dx) V_j^(1/d), h proportional to the local spacing; a file's h column.
  /// A suite case with h_modes expands into one case per mode, named NAME.MODE.
  bool h_per_particle = false;
  HMode h_mode = HMode::gather;
  std::vector<HMode> h_modes;  ///< as read (the expansion's list)
  std::vector<ParticleClass> classes;  ///< classes to check (default: all)
  /// Periodic axes (docs/suites.md, "Periodic cases"): a lattice's box is [0, count dx) along each
  /// (the lattice is periodic, perturbed positions wrapped into it); a particle file's box is
  /// [periodic_lo, periodic_hi) per axis. The neighbour search wraps through images.
  std::array<bool, 3> periodic{false, false, false};
  std::array<Real, 3> periodic_lo{0, 0, 0}, periodic_hi{0, 0, 0};
  bool is_periodic() const { return periodic[0] || periodic[1] || periodic[2]; }

  /// h for a kernel of the given support (kappa): h, h_over_dx * dx or support_over_dx * dx / kappa.
  Real h_for(int support) const;
};

}  // namespace mfv::verify
