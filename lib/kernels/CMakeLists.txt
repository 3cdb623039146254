add_library(mfv_kernels src/kernel.cpp)
add_library(MFVerify::kernels ALIAS mfv_kernels)
target_include_directories(mfv_kernels PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include> $<INSTALL_INTERFACE:include>)
target_link_libraries(mfv_kernels PUBLIC mfv_core PRIVATE mfv_warnings)
