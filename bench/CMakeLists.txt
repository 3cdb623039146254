# `mfverify bench` (always built: the command links it) and the Google Benchmark programs (with
# MFV_BUILD_BENCHMARKS and Google Benchmark). Not run by CTest: they print figures (bench/README.md).
find_package(OpenMP REQUIRED COMPONENTS CXX)
add_library(mfv_bench_command STATIC command/bench_command.cpp)
target_include_directories(mfv_bench_command PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/command/include)
target_link_libraries(mfv_bench_command PUBLIC CLI11::CLI11
                      PRIVATE mfv_cli_options mfv_batch mfv_schemes mfv_neighbors mfv_particles fmt::fmt OpenMP::OpenMP_CXX mfv_warnings)

if(NOT MFV_BUILD_BENCHMARKS)
  return()
endif()
find_package(benchmark QUIET)
if(NOT benchmark_FOUND)
  message(STATUS "Google Benchmark not found: benchmarks not built (install libbenchmark-dev)")
  return()
endif()
add_executable(bench_quadrature bench_quadrature.cpp)
target_link_libraries(bench_quadrature PRIVATE mfv_quadrature benchmark::benchmark)
if(CMAKE_SYSTEM_PROCESSOR MATCHES "x86_64|AMD64")
  add_executable(bench_x87 bench_x87.cpp)
  target_link_libraries(bench_x87 PRIVATE benchmark::benchmark)
endif()
