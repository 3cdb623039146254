add_library(mfv_core src/format.cpp src/error.cpp src/file.cpp src/sha256.cpp)
add_library(MFVerify::core ALIAS mfv_core)
target_include_directories(mfv_core PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include> $<INSTALL_INTERFACE:include>)
target_link_libraries(mfv_core PUBLIC Eigen3::Eigen PRIVATE mfv_warnings)
