# Particle files beyond CSV: VTK XML (pugixml, zlib) and HDF5, each in its own translation unit,
# behind mfv/particle_files/particle_file.hpp.
add_library(mfv_particle_files src/particle_file.cpp src/vtk.cpp src/hdf5.cpp)
add_library(MFVerify::particle_files ALIAS mfv_particle_files)
target_include_directories(mfv_particle_files PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include> $<INSTALL_INTERFACE:include>)
target_link_libraries(mfv_particle_files PUBLIC mfv_particles mfv_core PRIVATE pugixml::pugixml ZLIB::ZLIB PkgConfig::HDF5 fmt::fmt mfv_warnings)
