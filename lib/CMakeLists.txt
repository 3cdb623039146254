# The reference library: one target per module, linked one way (docs/design.md, "Modules").
#   core <- kernels, particles, neighbors;  particles <- fields;  neighbors <- geometry;
#   kernels, neighbors, particles <- schemes;  schemes, neighbors, kernels, particles <- batch;
#   kernels, geometry <- quadrature;  particles <- particle_files
add_subdirectory(core)
add_subdirectory(kernels)
add_subdirectory(particles)
add_subdirectory(neighbors)
add_subdirectory(fields)
if(NOT MFV_LIBS_ONLY)
  add_subdirectory(geometry)  # CGAL
  add_subdirectory(particle_files)  # pugixml, zlib, HDF5
endif()
add_subdirectory(schemes)
add_subdirectory(batch)     # the batch loops, with their own compile flags
if(NOT MFV_LIBS_ONLY)
  add_subdirectory(quadrature)  # GSL
  add_subdirectory(oracle)      # Boost.Multiprecision, header only
endif()
