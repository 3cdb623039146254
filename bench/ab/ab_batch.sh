#!/usr/bin/env bash
# A/B timing of two versions of the batch engine (the batch module, lib/batch, or at revisions
# before it lib/schemes/src/batch.cpp and its header, with the cell grid it bins with:
# lib/neighbors/src/cell_grid.cpp and its header) in ONE process, alternated round by round: on a
# host whose speed drifts, separate runs of two binaries compare the host's moods, not the code.
# Each version is compiled into its own namespace (mfv::va, mfv::vb) with the batch module's own
# flags and linked against a build's other libraries.
#
#   bench/ab/ab_batch.sh A B [ROUNDS [REPEATS]]     A, B: a git revision, or WT (the working tree)
#   env: BUILD (default build; its libraries and MFV_BATCH_LANES), N (particles per axis; default
#        1000 in 2D, 100 in 3D), DIM (2), SCHEME (cspm), XMAJOR=1 (numbered y fastest, as PySPH's
#        lattice), PERTURB=1 (0.1 dx), PROCS (processes, each timing all ROUNDS; default 2),
#        JOBS (compilers at once; default 2)
# Prints, one line per process, the minima of each (grid build and evaluation, ns per particle),
# the median and quartiles of B/A over the rounds (each round times A then B, REPEATS times each,
# minima), and a hash of each version's values (equal hashes: the same bits).
set -euo pipefail
root=$(cd "$(dirname "$0")/../.." && pwd)
build=$(cd "${BUILD:-$root/build}" && pwd)
[ $# -ge 2 ] || { sed -n 2,16p "$0"; exit 2; }
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
lanes=""
for flags_make in "$build/lib/batch/CMakeFiles/mfv_batch.dir/flags.make" "$build/lib/schemes/CMakeFiles/mfv_schemes.dir/flags.make"; do
  [ -f "$flags_make" ] && lanes=$(grep -o "MFV_BATCH_LANES=[48]" "$flags_make" | head -1) && [ -n "$lanes" ] && break
done
[ -n "$lanes" ] || { echo "ab_batch: $build is not a configured MFVerify build" >&2; exit 2; }
inc=""
for d in "$root"/lib/*/include; do inc="$inc -I$d"; done
flags="-std=c++20 -O3 -DNDEBUG -fopenmp -D$lanes $inc -isystem /usr/include/eigen3 -fno-math-errno -fno-trapping-math -march=native -DEIGEN_MAX_STATIC_ALIGN_BYTES=16"
[[ $(uname -m) == x86_64 ]] && flags="$flags -mno-mmx"
grid_flags="-std=c++20 -O2 -DNDEBUG -fopenmp -ffp-contract=off $inc -isystem /usr/include/eigen3"
jobs=${JOBS:-2}
# fetch REV PATH DEST: the file at PATH (from the root) of revision REV, or of the working tree.
fetch() {
  if [ "$1" = WT ]; then cp "$root/$2" "$3"; else git -C "$root" show "$1:$2" > "$3"; fi
}
# list REV DIR: the files of directory DIR (from the root) at revision REV, or in the working tree.
list() {
  if [ "$1" = WT ]; then
    if [ -d "$root/$2" ]; then (cd "$root" && find "$2" -maxdepth 1 -type f | sort); fi
  else
    git -C "$root" ls-tree --name-only "$1" "$2/" 2>/dev/null || true
  fi
}
# A compile in the background, at most $jobs at once; a failed one fails the script.
pids=()
compile() {
  "$@" &
  pids+=($!)
  if ((${#pids[@]} >= jobs)); then
    wait "${pids[0]}"
    pids=("${pids[@]:1}")
  fi
}
objects=()
for v in a b; do
  rev=$1; shift
  dir="$work/$v"
  mkdir -p "$dir"
  # The version's files, flattened into $dir: headers renamed NAME_$v.hpp (so that the driver can
  # include both versions' batch.hpp) and every include of one of them rewritten to match.
  files=$(list "$rev" lib/batch/src; list "$rev" lib/batch/include/mfv/batch)
  if [ -z "$files" ]; then
    files="lib/schemes/src/batch.cpp lib/schemes/include/mfv/schemes/batch.hpp"
  fi
  # The cell grid goes with each version too, compiled with its library's own flags: its binning
  # and sorts are the grid build's time.
  files="$files lib/neighbors/src/cell_grid.cpp lib/neighbors/include/mfv/neighbors/cell_grid.hpp"
  rewrite=""
  for f in $files; do
    name=$(basename "$f")
    case "$f" in
      *.hpp)
        local_name="${name%.hpp}_$v.hpp"
        include_path=${f#*/include/}
        [ "$include_path" = "$f" ] && include_path=$name  # an internal header, included by its name
        rewrite="$rewrite; s|#include \"$include_path\"|#include \"$local_name\"|"
        ;;
      *) local_name=$name ;;
    esac
    fetch "$rev" "$f" "$dir/$local_name"
  done
  for f in "$dir"/*; do
    sed -i "0,/^namespace mfv {/s//namespace mfv { namespace v$v {/; s|^}  // namespace mfv\$|} }  // namespace mfv::v$v|$rewrite" "$f"
  done
  for f in "$dir"/*.cpp; do
    if [ "$(basename "$f")" = cell_grid.cpp ]; then
      # shellcheck disable=SC2086
      compile g++ $grid_flags -I"$dir" -c "$f" -o "${f%.cpp}.o"
    else
      # shellcheck disable=SC2086
      compile g++ $flags -I"$dir" -c "$f" -o "${f%.cpp}.o"
    fi
    objects+=("${f%.cpp}.o")
  done
done
for p in "${pids[@]}"; do wait "$p"; done  # (a bare wait would hide a failed compile)
libs=""
for l in schemes neighbors kernels particles fields core; do
  f=$(find "$build/lib" -name "libmfv_$l.a" | head -1)
  [ -n "$f" ] && libs="$libs $f"
done
# shellcheck disable=SC2086
g++ $flags -I"$work/a" -I"$work/b" "$root/bench/ab/ab_batch.cpp" "${objects[@]}" -o "$work/ab" \
  -Wl,--start-group $libs -Wl,--end-group -lfmt
# PROCS processes, one line each: a process can time a version consistently slower than itself
# (its pages' placement), so a ratio is believed when the processes agree.
for ((run = 0; run < ${PROCS:-2}; ++run)); do "$work/ab" "${1:-20}" "${2:-3}"; done
