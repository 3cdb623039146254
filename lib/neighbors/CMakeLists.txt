add_library(mfv_neighbors src/neighbor_lists.cpp)
add_library(MFVerify::neighbors ALIAS mfv_neighbors)
target_include_directories(mfv_neighbors PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include> $<INSTALL_INTERFACE:include>)
target_link_libraries(mfv_neighbors PUBLIC mfv_core PRIVATE mfv_warnings)
