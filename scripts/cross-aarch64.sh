#!/usr/bin/env bash
# Cross-builds the batch loops' tests for aarch64 with Debian's GCC 12 cross compiler and runs
# them under qemu-aarch64 (user-mode emulation), at 4 double lanes (LANES below). What it checks that no
# x86-64 build can: the batch loops' non-x86 code (rounded_square's square through memory on a target
# whose base instruction set has FMA, std::experimental::simd without AVX), the neighbour
# library's -ffp-contract=off policy there, and the long double paths with a long double that
# is IEEE binary128 (software arithmetic) instead of x87's 80 bits (docs/robustness.md, "Other
# architectures").
#
#   scripts/cross-aarch64.sh
# Environment: BUILD_DIR (default build-aarch64), JOBS (default nproc), LANES (default 4, what the
# build chooses there; "4 8" for both widths).
#
# The CMake build itself, with cmake/aarch64-linux-gnu.cmake (the cross compiler, qemu as CTest's
# emulator) and MFV_LIBS_ONLY=ON: only the libraries without external dependencies (core,
# kernels, particles, neighbors, fields, schemes) with their own per-file flags, and
# tests/libs-only (test_batch with Boost.Test header-only, the fuzz_neighbors replay), so no
# arm64 Boost, GSL, CGAL or fmt is needed. MFV_NATIVE=OFF: the host is not the target.
set -euo pipefail
cd "$(dirname "$0")/.."
./scripts/install-deps.sh g++-aarch64-linux-gnu qemu-user
build=${BUILD_DIR:-build-aarch64}
jobs=${JOBS:-$(nproc)}
# Release at -O2 (without RelWithDebInfo's -g, which only slows the build): the optimisation of
# test.sh's build; the batch module gets its own -O3 from lib/batch/CMakeLists.txt.
configure=(--toolchain cmake/aarch64-linux-gnu.cmake -DMFV_LIBS_ONLY=ON -DMFV_NATIVE=OFF -DMFV_WERROR=ON
  -DCMAKE_BUILD_TYPE=Release "-DCMAKE_CXX_FLAGS_RELEASE=-O2 -DNDEBUG")

for lanes in ${LANES:-4}; do
  dir="$build/lanes$lanes"
  echo "cross-aarch64: $lanes lanes: configuring and building"
  cmake -S . -B "$dir" "${configure[@]}" "-DMFV_BATCH_LANES=$lanes" >/dev/null
  cmake --build "$dir" -j "$jobs"
  echo "cross-aarch64: $lanes lanes: test_batch and the fuzz_neighbors replay under qemu-aarch64"
  ctest --test-dir "$dir" --output-on-failure
done
echo "cross-aarch64: passed"
