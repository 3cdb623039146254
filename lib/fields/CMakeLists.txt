add_library(mfv_fields src/polynomial.cpp)
add_library(MFVerify::fields ALIAS mfv_fields)
target_include_directories(mfv_fields PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include> $<INSTALL_INTERFACE:include>)
target_link_libraries(mfv_fields PUBLIC mfv_particles mfv_core PRIVATE mfv_warnings)
