#!/usr/bin/env bash
# Builds MFVerify and its tests with AddressSanitizer and UndefinedBehaviorSanitizer and runs the
# quick test tier (ctest -LE full) under them; meant for .ci/run after ./scripts/test.sh, once its
# wall time is measured
# (docs/robustness.md, "Sanitizers"). Any sanitizer report fails the test that produced it:
# every error is fatal (-fno-sanitize-recover=all) and leaks are detected (LeakSanitizer).
# Environment: BUILD_DIR (default build-asan), CXX (default g++), JOBS (default nproc), LANES,
# NICE (default 0; 19 when sharing the machine with timing runs).
set -euo pipefail
cd "$(dirname "$0")/.."
./scripts/install-deps.sh
build=${BUILD_DIR:-build-asan}
jobs=${JOBS:-$(nproc)}
n=${NICE:-0}
flags="-fsanitize=address,undefined -fno-sanitize-recover=all -fno-omit-frame-pointer"
# The batch loops' other vector width: the normal build (test.sh) takes this machine's (8 double
# lanes where -march=native has AVX-512, else 4; lib/schemes/CMakeLists.txt), this one the
# other, so that each CI run tests both widths (LANES=4 or 8 overrides).
# The same question as lib/schemes/CMakeLists.txt asks: does -march=native define __AVX512F__?
if [ -n "${LANES:-}" ]; then lanes=$LANES
elif "${CXX:-g++}" -march=native -dM -E -x c++ /dev/null 2>/dev/null | grep -q '__AVX512F__'; then lanes=4
else lanes=8
fi
echo "sanitize: batch loops at $lanes double lanes"
start=$(date +%s)
# -O1: ASan's recommended level (fast enough, precise stacks); -g1: line tables only, enough for
# file:line in every report and much cheaper to compile than -g (CGAL). MFV_WERROR stays off: the normal
# build holds the warnings line; optimiser warnings that only instrumented code shows are not
# defects. Benchmarks are not built (their timings mean nothing under ASan).
nice -n "$n" cmake -S . -B "$build" -DCMAKE_CXX_COMPILER="${CXX:-g++}" -DCMAKE_BUILD_TYPE=RelWithDebInfo \
  -DCMAKE_CXX_FLAGS="$flags" -DCMAKE_CXX_FLAGS_RELWITHDEBINFO="-O1 -g1" -DMFV_BUILD_BENCHMARKS=OFF -DMFV_FULL_TESTS=OFF \
  -DMFV_BATCH_LANES="$lanes"
nice -n "$n" cmake --build "$build" -j"$jobs"
built=$(date +%s)
# The options every instrumented process gets (mfverify, the tests, the example programs and
# plugins they start). Uninstrumented children (python3, /bin/sh) ignore them; nothing is
# LD_PRELOADed: the runtime is linked into each instrumented executable, and the plugins that
# mfverify dlopens are instrumented like it.
#   detect_leaks=1             LeakSanitizer at exit (the default on x86_64 Linux, made explicit)
#   check_initialization_order static initialisation order fiascos
#   strict_string_checks       C string functions checked against their whole argument
#   detect_stack_use_after_return  stack frames kept alive after return
#   halt_on_error / print_stacktrace  UBSan: stop at the first report, with its stack
export ASAN_OPTIONS=${ASAN_OPTIONS:-detect_leaks=1:check_initialization_order=1:strict_init_order=1:strict_string_checks=1:detect_stack_use_after_return=1}
export UBSAN_OPTIONS=${UBSAN_OPTIONS:-halt_on_error=1:print_stacktrace=1}
status=0
nice -n "$n" ctest --test-dir "$build" -LE full --output-on-failure -j"$jobs" || status=$?
end=$(date +%s)
echo "sanitize: build $((built - start)) s, tests $((end - built)) s, total $((end - start)) s (ASan + UBSan, quick tier)"
exit $status
