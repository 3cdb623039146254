#!/usr/bin/env bash
# A/B timing of two versions of the batch engine (lib/schemes/src/batch.cpp, its header, and the
# cell grid it bins with: lib/neighbors/src/cell_grid.cpp and its header) in ONE
# process, alternated round by round: on a noisy VM (2026-12-22: a Zen 4 host whose speed changed
# by 1.5x for minutes at a time) separate runs of two binaries compare the host's moods, not the
# code. Each version is compiled into its own namespace (mfv::va, mfv::vb) with batch.cpp's own
# flags and linked against a build's other libraries.
#
#   bench/ab/ab_batch.sh A B [ROUNDS [REPEATS]]     A, B: a git revision, or WT (the working tree)
#   env: BUILD (default build; its libraries and MFV_BATCH_LANES), N (particles per axis; default
#        1000 in 2D, 100 in 3D), DIM (2), SCHEME (cspm), XMAJOR=1 (numbered y fastest, as PySPH's
#        lattice), PERTURB=1 (0.1 dx), PROCS (processes, each timing all ROUNDS; default 2)
# Prints, one line per process, the minima of each (grid build and evaluation, ns per particle),
# the median and quartiles of B/A over the rounds (each round times A then B, REPEATS times each,
# minima), and a hash of each version's values (equal hashes: the same bits).
set -euo pipefail
root=$(cd "$(dirname "$0")/../.." && pwd)
build=$(cd "${BUILD:-$root/build}" && pwd)
[ $# -ge 2 ] || { sed -n 2,15p "$0"; exit 2; }
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
lanes=$(grep -o "MFV_BATCH_LANES=[48]" "$build/lib/schemes/CMakeFiles/mfv_schemes.dir/flags.make" | head -1)
[ -n "$lanes" ] || { echo "ab_batch: $build is not a configured MFVerify build" >&2; exit 2; }
inc=""
for d in "$root"/lib/*/include; do inc="$inc -I$d"; done
flags="-std=c++20 -O3 -DNDEBUG -fopenmp -D$lanes $inc -isystem /usr/include/eigen3 -fno-math-errno -fno-trapping-math -march=native -DEIGEN_MAX_STATIC_ALIGN_BYTES=16"
[[ $(uname -m) == x86_64 ]] && flags="$flags -mno-mmx"
grid_flags="-std=c++20 -O2 -DNDEBUG -fopenmp -ffp-contract=off $inc -isystem /usr/include/eigen3"
# fetch REV PATH DEST: the file at PATH (from the root) of revision REV, or of the working tree.
fetch() {
  if [ "$1" = WT ]; then cp "$root/$2" "$3"; else git -C "$root" show "$1:$2" > "$3"; fi
}
pids=()
for v in a b; do
  rev=$1; shift
  mkdir -p "$work/$v"
  # The cell grid (lib/neighbors/src/cell_grid.cpp and its header) goes with each version too,
  # compiled with its library's own flags: its binning and sorts are the grid build's time.
  fetch "$rev" lib/schemes/src/batch.cpp "$work/$v/batch.cpp"
  fetch "$rev" lib/schemes/include/mfv/schemes/batch.hpp "$work/$v/batch_$v.hpp"
  fetch "$rev" lib/neighbors/src/cell_grid.cpp "$work/$v/cell_grid.cpp"
  fetch "$rev" lib/neighbors/include/mfv/neighbors/cell_grid.hpp "$work/$v/cell_grid_$v.hpp"
  for f in "$work/$v/batch.cpp" "$work/$v/batch_$v.hpp" "$work/$v/cell_grid.cpp" "$work/$v/cell_grid_$v.hpp"; do
    sed -i "0,/^namespace mfv {/s//namespace mfv { namespace v$v {/; s|^}  // namespace mfv\$|} }  // namespace mfv::v$v|" "$f"
    sed -i "s|#include \"mfv/neighbors/cell_grid.hpp\"|#include \"cell_grid_$v.hpp\"|" "$f"
  done
  sed -i "s|#include \"mfv/schemes/batch.hpp\"|#include \"batch_$v.hpp\"|" "$work/$v/batch.cpp"
  # shellcheck disable=SC2086
  g++ $flags -I"$work/$v" -c "$work/$v/batch.cpp" -o "$work/$v/batch.o" &
  pids+=($!)
  # shellcheck disable=SC2086
  g++ $grid_flags -I"$work/$v" -c "$work/$v/cell_grid.cpp" -o "$work/$v/cell_grid.o" &
  pids+=($!)
done
for p in "${pids[@]}"; do wait "$p"; done  # (a bare wait would hide a failed compile)
libs=""
for l in schemes neighbors kernels particles fields core; do
  f=$(find "$build/lib" -name "libmfv_$l.a" | head -1)
  [ -n "$f" ] && libs="$libs $f"
done
# shellcheck disable=SC2086
g++ $flags -I"$work/a" -I"$work/b" "$root/bench/ab/ab_batch.cpp" "$work/a/batch.o" "$work/b/batch.o" "$work/a/cell_grid.o" "$work/b/cell_grid.o" -o "$work/ab" \
  -Wl,--start-group $libs -Wl,--end-group -lfmt
# PROCS processes, one line each: on 2026-12-22 one process timed a version 11 % slower than
# itself (its pages, presumably), so a ratio is believed when the processes agree.
for ((run = 0; run < ${PROCS:-2}; ++run)); do "$work/ab" "${1:-20}" "${2:-3}"; done
