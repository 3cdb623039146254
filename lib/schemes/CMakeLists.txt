add_library(mfv_schemes src/stencil.cpp src/moment_engine.cpp src/builtin_schemes.cpp src/pair_schemes.cpp src/operator.cpp
            src/evaluate.cpp)
add_library(MFVerify::schemes ALIAS mfv_schemes)
target_include_directories(mfv_schemes PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include> $<INSTALL_INTERFACE:include>)
find_package(OpenMP REQUIRED COMPONENTS CXX)
target_link_libraries(mfv_schemes PUBLIC mfv_kernels mfv_neighbors mfv_particles mfv_core PRIVATE OpenMP::OpenMP_CXX mfv_warnings)
# The plugin ABI (mfv/schemes/plugin.h): plain C, header only; what a plugin compiles against.
add_library(mfv_plugin_abi INTERFACE)
add_library(MFVerify::plugin_abi ALIAS mfv_plugin_abi)
target_include_directories(mfv_plugin_abi INTERFACE $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
                           $<INSTALL_INTERFACE:include>)
