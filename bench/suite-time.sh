#!/usr/bin/env bash
# Wall time of the default suite (mfverify run), median over N runs (default 5), with the
# machine described. Usage: bench/suite-time.sh [N] [BUILD_DIR]. Goal: under 3 s.
set -euo pipefail
cd "$(dirname "$0")/.."
n=${1:-5}
build=${2:-build}
bin="$build/verify/mfverify"
[ -x "$bin" ] || { echo "build first: cmake --build $build --target mfverify" >&2; exit 2; }
echo "machine: $(nproc) cores, $(grep -m1 'model name' /proc/cpuinfo | cut -d: -f2 | sed 's/^ *//'), OMP_NUM_THREADS=${OMP_NUM_THREADS:-all}"
times=()
for i in $(seq "$n"); do
  start=$(date +%s%N)
  "$bin" run --quiet > /dev/null
  end=$(date +%s%N)
  t=$(awk -v a="$start" -v b="$end" 'BEGIN {printf "%.3f", (b - a) / 1e9}')
  times+=("$t")
  printf 'run %d: %.2f s\n' "$i" "$t"
done
median=$(printf '%s\n' "${times[@]}" | sort -g | awk '{a[NR]=$1} END {print (NR%2 ? a[(NR+1)/2] : (a[NR/2]+a[NR/2+1])/2)}')
printf 'default suite wall time: median %.2f s over %d runs (goal: < 3 s)\n' "$median" "$n"
