# Interface geometry. CGAL (exact rational kernel) stays inside this target's .cpp files.
find_package(CGAL REQUIRED)
add_library(mfv_geometry src/halfspace_sphere.cpp src/polygon_crack.cpp src/mesh.cpp src/classify.cpp)
add_library(MFVerify::geometry ALIAS mfv_geometry)
target_include_directories(mfv_geometry PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include> $<INSTALL_INTERFACE:include>)
target_link_libraries(mfv_geometry PUBLIC mfv_neighbors mfv_core PRIVATE CGAL::CGAL mfv_warnings)
