#!/usr/bin/env bash
# Builds MFVerify and its tests with AddressSanitizer and UndefinedBehaviorSanitizer and runs the
# quick test tier (ctest -LE full) under them; .ci/run runs it after ./scripts/test.sh
# (docs/robustness.md, "Sanitizers"). Any sanitizer report fails the test that produced it:
# every error is fatal (-fno-sanitize-recover=all) and leaks are detected (LeakSanitizer).
# The compiler is clang (14, Debian 12's), so that CI builds and tests with a second compiler:
# test.sh builds with GCC. Clang's UBSan also checks float-to-integer overflow, which GCC's does
# not; and the clang build found two defects that no GCC build shows (docs/robustness.md,
# "Sanitizers").
# Environment: BUILD_DIR (default build-asan), CXX (default clang++-14; g++ for GCC's
# sanitizers), JOBS (default nproc), LANES, NICE (default 0; 19 when sharing the machine with
# timing runs).
set -euo pipefail
cd "$(dirname "$0")/.."
cxx=${CXX:-clang++-14}
case "$(basename "$cxx")" in
  clang*) ./scripts/install-deps.sh clang-14 libomp-14-dev llvm-14 ;;  # llvm-14: the symbolizer
  *) ./scripts/install-deps.sh ;;
esac
build=${BUILD_DIR:-build-asan}
jobs=${JOBS:-$(nproc)}
n=${NICE:-0}
flags="-fsanitize=address,undefined -fno-sanitize-recover=all -fno-omit-frame-pointer"
# The batch loops' other vector width: the normal build (test.sh) takes this machine's (8 double
# lanes where -march=native has AVX-512, else 4; lib/batch/CMakeLists.txt), this one the
# other, so that each CI run tests both widths (LANES=4 or 8 overrides).
# The same question as lib/batch/CMakeLists.txt asks: does -march=native define __AVX512F__?
# (The macros captured first: piped into grep -q, which stops reading at the match, the
# compiler could die of SIGPIPE and pipefail then made the test false: g++ and clang alike got
# 8 lanes on an AVX-512 machine in 3 of 5 tries each.)
native_macros=$("$cxx" -march=native -dM -E -x c++ /dev/null 2>/dev/null || true)
if [ -n "${LANES:-}" ]; then lanes=$LANES
elif grep -q '__AVX512F__' <<< "$native_macros"; then lanes=4
else lanes=8
fi
echo "sanitize: $cxx, batch loops at $lanes double lanes"
start=$(date +%s)
# -O1: ASan's recommended level (fast enough, precise stacks); -g1: line tables only, enough for
# file:line in every report and much cheaper to compile than -g (CGAL). MFV_WERROR stays off: the normal
# build holds the warnings line; optimiser warnings that only instrumented code shows are not
# defects. Benchmarks are not built (their timings mean nothing under ASan), nor the Python module
# (an instrumented extension cannot be loaded into an uninstrumented python3).
nice -n "$n" cmake -S . -B "$build" -DCMAKE_CXX_COMPILER="$cxx" -DCMAKE_BUILD_TYPE=RelWithDebInfo \
  -DCMAKE_CXX_FLAGS="$flags" -DCMAKE_CXX_FLAGS_RELWITHDEBINFO="-O1 -g1" -DMFV_BUILD_BENCHMARKS=OFF -DMFV_FULL_TESTS=OFF \
  -DMFV_PYTHON=OFF -DMFV_BATCH_LANES="$lanes"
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
# Clang's runtime looks for llvm-symbolizer on PATH, which Debian installs versioned only.
[ -z "${ASAN_SYMBOLIZER_PATH:-}" ] && [ -x /usr/lib/llvm-14/bin/llvm-symbolizer ] && export ASAN_SYMBOLIZER_PATH=/usr/lib/llvm-14/bin/llvm-symbolizer
status=0
nice -n "$n" ctest --test-dir "$build" -LE full --output-on-failure -j"$jobs" || status=$?
end=$(date +%s)
echo "sanitize: build $((built - start)) s, tests $((end - built)) s, total $((end - start)) s ($cxx, ASan + UBSan, quick tier)"
exit $status
