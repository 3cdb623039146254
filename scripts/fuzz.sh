#!/usr/bin/env bash
# Builds the libFuzzer targets (tests/fuzz) with clang, ASan and UBSan in a separate build
# directory and runs each, one at a time, in one process on one core (libFuzzer's default
# in-process mode: no -jobs/-workers forks; PARALLEL=2 runs two targets at once) (docs/robustness.md,
# "Fuzzing").
#
#   scripts/fuzz.sh [RUNS | SECONDSs] [TARGET...]
#     RUNS       executions per target (default 10000000), e.g. scripts/fuzz.sh 1000000
#     SECONDSs   a time budget per target instead, e.g. scripts/fuzz.sh 300s
#     TARGET     fuzz_number, fuzz_particle_csv, ... (default: all)
# Environment: BUILD_DIR (default build-fuzz), CXX (default clang++-14), FUZZ_JOBS (parallel
# builds, default 2), NICE (default 19: fuzzing must not disturb timing runs), MAX_TIME (seconds:
# also stop a target after that long when RUNS are given, e.g. MAX_TIME=600 scripts/fuzz.sh),
# FUZZ_NO_BUILD=1 (run the targets already built), PARALLEL (targets run at once, default 1;
# each is still one single-threaded libFuzzer process), MAX_LEN (largest input, default 4096:
# libFuzzer's own default; longer inputs slow every target down and add little for these
# line- and token-structured formats), FUZZ_TMPDIR (scratch files of the targets that read a path,
# default /dev/shm: on a disk file system the per-input write and fsync cost more than the parse).
# Corpora: the seeds (tests/corpus, tests/cli/data, reference/, verify/suites) are copied into
# BUILD_DIR/corpus/TARGET, which keeps what libFuzzer adds between runs; crash inputs go to
# BUILD_DIR/crashes/TARGET/. Exit code 1 when any target found a crash, leak or timeout.
set -euo pipefail
cd "$(dirname "$0")/.."
root=$PWD
build=${BUILD_DIR:-build-fuzz}
cxx=${CXX:-clang++-14}
nice_level=${NICE:-19}
budget=${1:-10000000}
shift || true
all=(fuzz_number fuzz_particle_csv fuzz_external_output fuzz_reference_json fuzz_suite_toml fuzz_interface_toml
     fuzz_polygon_csv fuzz_mesh fuzz_published_csv fuzz_results_json fuzz_compare_toml fuzz_history_db fuzz_neighbors
     fuzz_vtk fuzz_hdf5 fuzz_hdf5_reply)
targets=("$@")
[ ${#targets[@]} -eq 0 ] && targets=("${all[@]}")
case "$budget" in
  *s) limit=(-max_total_time="${budget%s}" -runs=-1) ;;
  *)  limit=(-runs="$budget") ;;
esac
[ -n "${MAX_TIME:-}" ] && limit+=(-max_total_time="$MAX_TIME")

if [ "${FUZZ_NO_BUILD:-0}" != "1" ]; then
mkdir -p "$build"
flags="-fsanitize=fuzzer-no-link,address,undefined -fno-sanitize-recover=all -fno-omit-frame-pointer -g -O1"
nice -n "$nice_level" cmake -S . -B "$build" -DCMAKE_CXX_COMPILER="$cxx" -DCMAKE_BUILD_TYPE=RelWithDebInfo \
  -DCMAKE_CXX_FLAGS="$flags" -DCMAKE_CXX_FLAGS_RELWITHDEBINFO="-O1 -g" -DMFV_FUZZ=ON -DMFV_BUILD_TESTS=OFF -DMFV_PYTHON=OFF \
  -DMFV_BUILD_BENCHMARKS=OFF > "$build/configure.log" 2>&1 || { cat "$build/configure.log"; exit 2; }
nice -n "$nice_level" cmake --build "$build" -j"${FUZZ_JOBS:-2}" --target "${targets[@]}"
fi

# Seeds per target: the corpus files of the format it parses.
seeds() {
  case "$1" in
    fuzz_number) printf '%s\n' "$root/tests/fuzz/seeds/number" ;;
    fuzz_particle_csv) printf '%s\n' "$root"/tests/corpus/csv/*.csv "$root"/tests/cli/data/*.csv ;;
    fuzz_external_output) printf '%s\n' "$root/tests/fuzz/seeds/external" ;;
    fuzz_reference_json) printf '%s\n' "$root"/tests/corpus/reference/*.json "$root"/reference/computed/*.json "$root/tests/fuzz/seeds/reference" ;;
    fuzz_suite_toml) printf '%s\n' "$root"/tests/corpus/suite/*.toml "$root"/verify/suites/*.toml "$root"/reference/tolerances.toml ;;
    fuzz_interface_toml) printf '%s\n' "$root"/tests/corpus/geometry/*.toml "$root"/tests/cli/data/*.toml ;;
    fuzz_polygon_csv) printf '%s\n' "$root"/tests/corpus/geometry/*.csv ;;
    fuzz_mesh) printf '%s\n' "$root/tests/fuzz/seeds/mesh" ;;
    fuzz_published_csv) printf '%s\n' "$root"/reference/published/*.csv ;;
    fuzz_results_json) printf '%s\n' "$root/tests/fuzz/seeds/results" "$root"/tests/corpus/results/*.json ;;
    fuzz_compare_toml) printf '%s\n' "$root"/reference/compare.toml "$root"/tests/corpus/compare/*.toml ;;
    fuzz_history_db) printf '%s\n' "$root/tests/fuzz/seeds/history" "$root"/tests/corpus/history/*.db ;;
    fuzz_neighbors) printf '%s\n' "$root/tests/fuzz/seeds/neighbors" ;;
    fuzz_vtk) printf '%s\n' "$root"/tests/particle_files/data/*.vt? "$root"/tests/corpus/particle_files/*.vtu ;;
    fuzz_hdf5) printf '%s\n' "$root"/tests/particle_files/data/*.h5 "$root"/tests/corpus/particle_files/*.h5 ;;
    fuzz_hdf5_reply) printf '%s\n' "$root/tests/fuzz/seeds/hdf5_reply" ;;
  esac
}

scratch=${FUZZ_TMPDIR:-/dev/shm}
[ -d "$scratch" ] && [ -w "$scratch" ] || scratch=${TMPDIR:-/tmp}
max_len=${MAX_LEN:-4096}
parallel=${PARALLEL:-1}

# The largest input of target T: a history database is at least three pages of 512 bytes and its
# seeds (tests/fuzz/seeds/history) are up to 8 KB; the VTK and HDF5 seeds are up to 16 KB.
target_max_len() {
  case "$1" in
    fuzz_history_db | fuzz_vtk | fuzz_hdf5 | fuzz_hdf5_reply) echo $((max_len > 16384 ? max_len : 16384)) ;;
    *) echo "$max_len" ;;
  esac
}

# run_target T: fuzzes T and writes its row of the table to BUILD_DIR/T.row.
run_target() {
  local t=$1
  corpus="$build/corpus/$t"
  crashes="$build/crashes/$t"
  mkdir -p "$corpus" "$crashes"
  for s in $(seeds "$t"); do
    if [ -d "$s" ]; then cp -n "$s"/* "$corpus"/ 2>/dev/null || true
    elif [ -f "$s" ]; then cp -n "$s" "$corpus/seed-$(basename "$(dirname "$s")")-$(basename "$s")"; fi
  done
  log="$build/$t.log"
  start=$(date +%s.%N)
  set +e
  TMPDIR=$scratch \
  ASAN_OPTIONS=${ASAN_OPTIONS:-detect_leaks=1:abort_on_error=0} \
  UBSAN_OPTIONS=${UBSAN_OPTIONS:-print_stacktrace=1:halt_on_error=1} \
    nice -n "$nice_level" "$build/tests/fuzz/$t" "${limit[@]}" -timeout=20 -rss_limit_mb=2048 \
      -max_len="$(target_max_len "$t")" -print_final_stats=1 -artifact_prefix="$crashes/" "$corpus" > "$log" 2>&1
  rc=$?
  set -e
  end=$(date +%s.%N)
  runs=$(sed -n 's/^stat::number_of_executed_units: *//p' "$log" | tail -1)
  rate=$(sed -n 's/^stat::average_exec_per_sec: *//p' "$log" | tail -1)
  # crash-, leak-, timeout-, oom- inputs are findings; slow-unit- files only record an input that
  # took over 10 s of wall time, which is also what a stopped or starved process shows.
  found=$(find "$crashes" -type f ! -name 'slow-unit-*' | wc -l)
  result="ok"
  if [ "$rc" -ne 0 ] || [ "$found" -ne 0 ]; then
    result="FOUND $found input(s) in $crashes (exit $rc; log $log)"
  fi
  printf '%-22s %12s %10s %8.0f %s\n' "$t" "${runs:-?}" "${rate:-?}" "$(echo "$end - $start" | bc)" "$result" \
    > "$build/$t.row"
}

for t in "${targets[@]}"; do
  rm -f "$build/$t.row"
  while [ "$(jobs -rp | wc -l)" -ge "$parallel" ]; do wait -n || true; done
  run_target "$t" &
done
wait
status=0
printf '%-22s %12s %10s %8s %s\n' target executions exec/s seconds result
for t in "${targets[@]}"; do
  if [ -f "$build/$t.row" ]; then cat "$build/$t.row"; else echo "$t: no result"; status=1; fi
  grep -q ' ok$' "$build/$t.row" 2>/dev/null || status=1
done
exit $status
