# The batch evaluators (mfv/batch/batch.hpp): sph, shepard and cspm over a whole particle set,
# the fast path beside the generic engine of mfv_schemes. Depends on schemes (the operators'
# outputs and diagnostics), neighbors (the cell grid), kernels, particles and core; nothing in
# the library depends on it. One translation unit (src/batch.cpp says why), its parts by concern
# in the internal headers beside it.
set(mfv_batch_sources src/batch.cpp)
add_library(mfv_batch ${mfv_batch_sources})
add_library(MFVerify::batch ALIAS mfv_batch)
target_include_directories(mfv_batch PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include> $<INSTALL_INTERFACE:include>)
find_package(OpenMP REQUIRED COMPONENTS CXX)
target_link_libraries(mfv_batch PUBLIC mfv_schemes mfv_kernels mfv_neighbors mfv_particles mfv_core
                      PRIVATE OpenMP::OpenMP_CXX mfv_warnings)
# The flags of the batch loops, on this module's sources only (never directory-wide: -march=native
# must not reach code that runs on other machines or shares types with other translation units).
# The candidate loop vectorises only without errno and trap semantics (neither changes a result:
# no errno is read, no floating-point trap is enabled). MFV_NATIVE adds -march=native (wider
# vectors, FMA): built and run on the same machine. EIGEN_MAX_STATIC_ALIGN_BYTES=16 keeps Eigen's
# fixed-size types laid out as in every other translation unit (with AVX, Eigen would align them
# to 32 or 64 bytes: classes holding them, like CellGrid, would then differ between files, an
# ODR violation).
option(MFV_NATIVE "Compile the batch evaluators for the build machine (-march=native)" ON)
set(mfv_batch_flags -O3 -fno-math-errno -fno-trapping-math)
set(mfv_batch_native -march=native -DEIGEN_MAX_STATIC_ALIGN_BYTES=16)
if(MFV_NATIVE)
  list(APPEND mfv_batch_flags ${mfv_batch_native})
endif()
# No MMX registers in the batch loops: GCC 12 for generic x86-64 (MFV_NATIVE=OFF) at 8 lanes
# moved 64-bit values through %mm registers without emms, which left the x87 stack full (every
# later long double operation gave NaN): guarded by tests/batch/test_batch.cpp, run by
# scripts/generic-x86-64.sh; docs/robustness.md, "Other architectures". The -march=native objects
# use no MMX: the flag does not change them.
if(CMAKE_CXX_COMPILER_ID STREQUAL "GNU" AND CMAKE_SYSTEM_PROCESSOR MATCHES "x86_64|AMD64")
  list(APPEND mfv_batch_flags -mno-mmx)
endif()
set_source_files_properties(${mfv_batch_sources} PROPERTIES COMPILE_OPTIONS "${mfv_batch_flags}")
# The double lanes of the batch loops (batch_lanes<double>): 8 where the batch module is compiled
# for AVX-512, else 4 (docs/performance.md gives the figures behind the choice). A PUBLIC
# definition, so that every translation unit and every user of the target sees the same value;
# MFV_BATCH_LANES=4 or 8 set by hand overrides the choice (both widths pass the tests, with
# native vectors and as std::experimental::simd's fixed_size: scripts/generic-x86-64.sh and
# scripts/cross-aarch64.sh; docs/robustness.md, "Other architectures").
set(MFV_BATCH_LANES "" CACHE STRING "Double lanes of the batch loops: 4, 8, or empty to choose by the build machine")
if(MFV_BATCH_LANES STREQUAL "")
  set(mfv_lanes 4)
  if(MFV_NATIVE)
    # Asked again at every configure (a build directory may move to another machine).
    include(CheckCXXSourceCompiles)
    include(CMakePushCheckState)
    cmake_push_check_state(RESET)
    set(CMAKE_REQUIRED_FLAGS -march=native)
    unset(MFV_NATIVE_HAS_AVX512 CACHE)
    check_cxx_source_compiles("#ifndef __AVX512F__\n#error no AVX-512\n#endif\nint main() { return 0; }" MFV_NATIVE_HAS_AVX512)
    cmake_pop_check_state()
    if(MFV_NATIVE_HAS_AVX512)
      set(mfv_lanes 8)
    endif()
  endif()
elseif(MFV_BATCH_LANES STREQUAL "4" OR MFV_BATCH_LANES STREQUAL "8")
  set(mfv_lanes ${MFV_BATCH_LANES})
else()
  message(FATAL_ERROR "MFV_BATCH_LANES must be 4, 8 or empty, not '${MFV_BATCH_LANES}'")
endif()
message(STATUS "MFVerify batch loops: ${mfv_lanes} double lanes")
target_compile_definitions(mfv_batch PUBLIC MFV_BATCH_LANES=${mfv_lanes})
