add_library(mfv_particles src/particle_set.cpp src/csv.cpp src/columns.cpp src/generators.cpp src/periodic.cpp)
add_library(MFVerify::particles ALIAS mfv_particles)
target_include_directories(mfv_particles PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include> $<INSTALL_INTERFACE:include>)
target_link_libraries(mfv_particles PUBLIC mfv_core PRIVATE mfv_warnings)
