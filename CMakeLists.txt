cmake_minimum_required(VERSION 3.25)
project(MFVerify VERSION 0.1.0 DESCRIPTION "Verification harness for meshfree operator consistency" LANGUAGES CXX)

option(MFV_BUILD_TESTS "Build the Boost.Test suites" ${PROJECT_IS_TOP_LEVEL})
option(MFV_FULL_TESTS "Also register the full (slow) test tier" OFF)
option(MFV_WERROR "Treat warnings as errors" OFF)
# Only the libraries without external dependencies but Eigen and OpenMP (core, kernels,
# particles, neighbors, fields, schemes, batch) and the tests of the batch loops on them (test_batch
# with Boost.Test header-only, the fuzz_neighbors replay): what a cross build for another
# processor can compile and run without that processor's Boost, GSL, CGAL or fmt libraries
# (scripts/cross-aarch64.sh, with cmake/aarch64-linux-gnu.cmake), or a quick build of them for
# another instruction set of the host (scripts/generic-x86-64.sh); docs/robustness.md, "Other
# architectures".
# The MPI build: mfverify converge under mpiexec, the study decomposed over the ranks (OpenMPI
# from Debian; docs/mpi.md). Off: nothing of MPI is built or needed.
option(MFV_MPI "Build mfverify with MPI (mpiexec -n P mfverify converge ...)" OFF)
option(MFV_LIBS_ONLY "Build only the dependency-free libraries and the batch loops' tests (cross builds)" OFF)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE RelWithDebInfo CACHE STRING "Build type" FORCE)
endif()

find_package(Eigen3 3.3 REQUIRED NO_MODULE)
if(NOT MFV_LIBS_ONLY)
  find_package(fmt REQUIRED)
  find_package(CLI11 REQUIRED)
  find_package(pugixml REQUIRED)
  find_package(ZLIB REQUIRED)
  # HDF5 through pkg-config (FindHDF5 probes with a C compiler, which a C++ project using the
  # installed package need not enable).
  find_package(PkgConfig REQUIRED)
  pkg_check_modules(HDF5 REQUIRED IMPORTED_TARGET hdf5)
endif()

# Warning flags as an interface target, linked PRIVATE so they never leak to users.
add_library(mfv_warnings INTERFACE)
target_compile_options(mfv_warnings INTERFACE -Wall -Wextra -Wpedantic -Wshadow -Wnon-virtual-dtor
                       -Wold-style-cast -Woverloaded-virtual $<$<BOOL:${MFV_WERROR}>:-Werror>)

# The Python module `mfverify` (python/, pybind11 and Debian's python3): built when pybind11 is
# found, off with -DMFV_PYTHON=OFF. The libraries it links are then position independent
# (without semantic interposition, so that calls inside them stay direct).
if(NOT MFV_LIBS_ONLY)
  if(NOT DEFINED Python_EXECUTABLE AND EXISTS /usr/bin/python3)
    set(Python_EXECUTABLE /usr/bin/python3 CACHE FILEPATH "the Python the module is built for (Debian's)")
  endif()
  set(PYBIND11_FINDPYTHON ON)
  find_package(pybind11 2.6 CONFIG QUIET)
  option(MFV_PYTHON "Build the Python module mfverify (pybind11)" ${pybind11_FOUND})
  if(MFV_PYTHON)
    if(NOT pybind11_FOUND)
      message(FATAL_ERROR "MFV_PYTHON=ON needs pybind11 (apt-get install pybind11-dev python3-dev)")
    endif()
    set(CMAKE_POSITION_INDEPENDENT_CODE ON)
    add_compile_options(-fno-semantic-interposition)
  endif()
endif()

include(GNUInstallDirs)
add_subdirectory(lib)
if(MFV_LIBS_ONLY)
  if(MFV_BUILD_TESTS)
    enable_testing()
    add_subdirectory(tests/libs-only)
  endif()
  return()
endif()
add_subdirectory(verify)
option(MFV_BUILD_BENCHMARKS "Build the benchmarks (needs Google Benchmark)" ${PROJECT_IS_TOP_LEVEL})
add_subdirectory(bench)  # `mfverify bench` always; the Google Benchmark programs with MFV_BUILD_BENCHMARKS
if(MFV_PYTHON)
  add_subdirectory(python)
endif()
include(cmake/Install.cmake)

if(MFV_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()

# libFuzzer targets for every parser (tests/fuzz, scripts/fuzz.sh); clang only.
option(MFV_FUZZ "Build the libFuzzer targets of tests/fuzz (clang)" OFF)
if(MFV_FUZZ)
  add_subdirectory(tests/fuzz)
endif()
