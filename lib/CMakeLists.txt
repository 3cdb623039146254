# The reference library: one target per module, linked one way (DESIGN.md section 6).
#   core <- kernels, particles, neighbors;  particles <- fields;  neighbors <- geometry;
#   kernels, neighbors, particles <- schemes;  kernels, geometry <- quadrature
add_subdirectory(core)
add_subdirectory(kernels)
add_subdirectory(particles)
add_subdirectory(neighbors)
add_subdirectory(fields)
add_subdirectory(geometry)
add_subdirectory(schemes)
add_subdirectory(quadrature)
