# Continuous kernel integrals. GSL stays inside this target's .cpp files.
find_package(GSL REQUIRED)
add_library(mfv_quadrature src/integrate.cpp src/continuous.cpp)
add_library(MFVerify::quadrature ALIAS mfv_quadrature)
target_include_directories(mfv_quadrature PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include> $<INSTALL_INTERFACE:include>)
target_link_libraries(mfv_quadrature PUBLIC mfv_kernels mfv_geometry mfv_core PRIVATE GSL::gsl mfv_warnings)
