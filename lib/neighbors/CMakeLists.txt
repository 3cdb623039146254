add_library(mfv_neighbors src/cell_grid.cpp src/neighbor_lists.cpp)
find_package(OpenMP REQUIRED COMPONENTS CXX)
add_library(MFVerify::neighbors ALIAS mfv_neighbors)
target_include_directories(mfv_neighbors PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include> $<INSTALL_INTERFACE:include>)
target_link_libraries(mfv_neighbors PUBLIC mfv_core PRIVATE OpenMP::OpenMP_CXX mfv_warnings)
# The neighbour test's squared distance is a sum of rounded squares (squared_distance(),
# neighbor_lists.hpp) on every target: no fusion into multiply-adds, which GCC does by default
# where the base instruction set has FMA (aarch64, ppc64le; not generic x86-64).
target_compile_options(mfv_neighbors PRIVATE $<$<CXX_COMPILER_ID:GNU,Clang>:-ffp-contract=off>)
