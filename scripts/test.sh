#!/usr/bin/env bash
# Builds MFVerify and runs the quick test tier (the README's test command; .ci/run calls it).
# Options: BUILD_DIR (default build), FULL=1 to also run the full tier, MPI=0 for the build
# without MPI (the default builds mfverify with MPI and runs its tests under mpiexec: docs/mpi.md).
set -euo pipefail
cd "$(dirname "$0")/.."
build=${BUILD_DIR:-build}
full=OFF
[ "${FULL:-0}" = "1" ] && full=ON
# The full tier's tests of a real browser and of PySPH need their packages (they skip without).
if [ "$full" = ON ]; then ./scripts/install-deps.sh chromium python3-pysph python3-vtk9; else ./scripts/install-deps.sh; fi
cmake -S . -B "$build" -DCMAKE_BUILD_TYPE=RelWithDebInfo -DMFV_WERROR=ON -DMFV_FULL_TESTS=$full -DMFV_MPI=$([ "${MPI:-1}" = 0 ] && echo OFF || echo ON)
cmake --build "$build" -j"$(nproc)"
ctest --test-dir "$build" --output-on-failure -j"$(nproc)"
