# The reference library: one target per module, linked one way (DESIGN.md section 6).
#   core <- kernels, particles, neighbors;  particles <- fields;  neighbors <- geometry;
#   kernels, neighbors, particles <- schemes;  kernels, geometry <- quadrature
add_subdirectory(core)
add_subdirectory(kernels)
add_subdirectory(particles)
add_subdirectory(neighbors)
add_subdirectory(fields)
if(NOT MFV_LIBS_ONLY)
  add_subdirectory(geometry)  # CGAL
endif()
add_subdirectory(schemes)
if(NOT MFV_LIBS_ONLY)
  add_subdirectory(quadrature)  # GSL
  add_subdirectory(oracle)      # Boost.Multiprecision, header only
endif()
