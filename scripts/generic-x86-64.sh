#!/usr/bin/env bash
# The batch loops' tests built for generic x86-64 (MFV_NATIVE=OFF: SSE2, no AVX) at 4 double
# lanes (what MFV_NATIVE=OFF chooses) and 8, where the batch loops' vectors are
# std::experimental::simd's fixed_size ABI (two or four SSE registers) instead of one native
# register: the ABI in which GCC 12 -O3 miscompiled stdx::max and then used MMX registers
# without emms, at 8 lanes (lib/batch/src/simd.hpp, vmax(); lib/batch/CMakeLists.txt, -mno-mmx;
# docs/robustness.md, "Other architectures"), and which no -march=native build on an AVX-512 or
# AVX2 machine compiles. The same CMake build as scripts/cross-aarch64.sh
# (MFV_LIBS_ONLY=ON: the dependency-free libraries, test_batch and the fuzz_neighbors replay), run
# natively.
#
#   scripts/generic-x86-64.sh
# Environment: BUILD_DIR (default build-generic-x86-64), JOBS (default nproc), LANES (default "4 8").
set -euo pipefail
cd "$(dirname "$0")/.."
./scripts/install-deps.sh
build=${BUILD_DIR:-build-generic-x86-64}
jobs=${JOBS:-$(nproc)}
for lanes in ${LANES:-4 8}; do
  dir="$build/lanes$lanes"
  echo "generic-x86-64: $lanes lanes: configuring and building"
  cmake -S . -B "$dir" -DMFV_LIBS_ONLY=ON -DMFV_NATIVE=OFF -DMFV_WERROR=ON "-DMFV_BATCH_LANES=$lanes" \
    -DCMAKE_BUILD_TYPE=Release "-DCMAKE_CXX_FLAGS_RELEASE=-O2 -DNDEBUG" >/dev/null
  cmake --build "$dir" -j "$jobs"
  echo "generic-x86-64: $lanes lanes: test_batch and the fuzz_neighbors replay"
  ctest --test-dir "$dir" --output-on-failure
done
echo "generic-x86-64: passed"
