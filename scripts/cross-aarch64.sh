#!/usr/bin/env bash
# Cross-builds the batch loops' tests for aarch64 with Debian's GCC 12 cross compiler and runs
# them under qemu-aarch64 (user-mode emulation), at 4 double lanes (LANES below). What it checks that no
# x86-64 build can: batch.cpp's non-x86 code (rounded_square's square through memory on a target
# whose base instruction set has FMA, std::experimental::simd without AVX), the neighbour
# library's -ffp-contract=off policy there, and the long double paths with a long double that
# is IEEE binary128 (software arithmetic) instead of x87's 80 bits (docs/robustness.md, "Other
# architectures").
#
#   scripts/cross-aarch64.sh
# Environment: BUILD_DIR (default build-aarch64), JOBS (default nproc), LANES (default 4; "4 8" for
# both: at 8 lanes test_batch fails in the packed instrument, see docs/robustness.md).
#
# Only the libraries without external dependencies are built (core, fields, kernels, neighbors,
# particles, schemes: the batch loops and the generic engine they are compared with), with the
# flags lib/*/CMakeLists.txt give them, without CMake (no cross CMake toolchain or arm64 Boost,
# GSL, CGAL needed): tests/schemes/test_batch.cpp is compiled against Boost.Test's header-only
# form, and the fuzz_neighbors replay (tests/fuzz) as in CTest (its seeds and 20,000 random
# inputs).
set -euo pipefail
cd "$(dirname "$0")/.."
src=$PWD
./scripts/install-deps.sh g++-aarch64-linux-gnu qemu-user
build=${BUILD_DIR:-build-aarch64}
jobs=${JOBS:-$(nproc)}
cxx=aarch64-linux-gnu-g++
mkdir -p "$build"
modules=(core fields kernels neighbors particles schemes)
inc=()
for d in "${modules[@]}"; do inc+=("-I$src/lib/$d/include"); done
inc+=("-I$src/tests/common" -isystem /usr/include/eigen3)
warn=(-Wall -Wextra -Wpedantic -Wshadow -Wnon-virtual-dtor -Wold-style-cast -Woverloaded-virtual -Wno-psabi -Werror)
# Boost.Test, header-only (the Debian arm64 library is not installed): a wrapper that includes
# its implementation before the test's own #include <boost/test/unit_test.hpp>.
cat > "$build/test_batch_aarch64.cpp" <<EOF
#define BOOST_TEST_MODULE batch
#include <boost/test/included/unit_test.hpp>
#include "$src/tests/schemes/test_batch.cpp"
EOF
export QEMU_LD_PREFIX=/usr/aarch64-linux-gnu
for lanes in ${LANES:-4}; do
  obj="$build/lanes$lanes"
  mkdir -p "$obj"
  common=(-std=c++20 -O2 -DNDEBUG -fopenmp "-DMFV_BATCH_LANES=$lanes" "${inc[@]}")
  echo "cross-aarch64: $lanes lanes: compiling the libraries"
  pids=()
  for f in $(printf 'lib/%s/src/*.cpp ' "${modules[@]}"); do
    # The per-file flags of lib/schemes/CMakeLists.txt (batch.cpp; MFV_NATIVE's -march=native
    # is left out: the host is not the target) and lib/neighbors/CMakeLists.txt.
    case $f in
      */batch.cpp) extra=(-O3 -fno-math-errno -fno-trapping-math) ;;
      lib/neighbors/*) extra=(-ffp-contract=off) ;;
      *) extra=() ;;
    esac
    "$cxx" "${common[@]}" "${warn[@]}" "${extra[@]}" -c "$f" -o "$obj/$(basename "$f").o" &
    pids+=($!)
    if (( ${#pids[@]} >= jobs )); then
      wait "${pids[0]}"
      pids=("${pids[@]:1}")
    fi
  done
  for p in "${pids[@]}"; do wait "$p"; done
  echo "cross-aarch64: $lanes lanes: compiling the tests"
  libs=("$obj"/*.cpp.o)
  "$cxx" "${common[@]}" "-DMFV_SOURCE_DIR=\"$src\"" -w "$build/test_batch_aarch64.cpp" "${libs[@]}" -o "$obj/test_batch"
  "$cxx" "${common[@]}" "${warn[@]}" tests/fuzz/fuzz_neighbors.cpp tests/fuzz/replay_main.cpp "${libs[@]}" \
    -o "$obj/test_fuzz_neighbors_replay"
  echo "cross-aarch64: $lanes lanes: test_batch under qemu-aarch64"
  OMP_NUM_THREADS=2 qemu-aarch64 "$obj/test_batch"
  echo "cross-aarch64: $lanes lanes: fuzz_neighbors replay under qemu-aarch64"
  OMP_NUM_THREADS=1 qemu-aarch64 "$obj/test_fuzz_neighbors_replay" --random 20000 1 400 tests/fuzz/seeds/neighbors/*.bin
done
echo "cross-aarch64: passed"
