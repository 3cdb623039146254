# Benchmarks (Google Benchmark). Not run by CTest: they print figures (bench/README.md).
find_package(benchmark QUIET)
if(NOT benchmark_FOUND)
  message(STATUS "Google Benchmark not found: benchmarks not built (install libbenchmark-dev)")
  return()
endif()
add_executable(bench_quadrature bench_quadrature.cpp)
target_link_libraries(bench_quadrature PRIVATE mfv_quadrature benchmark::benchmark)
