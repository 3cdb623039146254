// The particle-file targets' common step (fuzz_vtk, fuzz_hdf5, fuzz_hdf5_reply): the columns a
// reader returned made particles under the CSV's rules, in the dimension they give, long double
// in 1D and 3D and double in 2D (both scalars, as commands read them).
#pragma once

#include "mfv/particles/columns.hpp"

namespace mfv::fuzz {

inline void particles_of(const ParticleColumns& c) {
  switch (columns_dimension(c)) {
    case 1: (void)particles_from_columns<1, long double>(c); break;
    case 2: (void)particles_from_columns<2, double>(c); break;
    default: (void)particles_from_columns<3, long double>(c); break;
  }
}

}  // namespace mfv::fuzz
