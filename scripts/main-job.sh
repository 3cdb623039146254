#!/usr/bin/env bash
# Sets everything up and runs the main job: builds MFVerify, reproduces the seed paper's
# Tables 1-4 against the published values and writes the report reports/seed/tables.md.
# Exit code: that of the run (0 all cells reproduced, 1 a mismatch, 2 bad input).
set -euo pipefail
cd "$(dirname "$0")/.."
./scripts/install-deps.sh
build=${BUILD_DIR:-build}
cmake -S . -B "$build" -DCMAKE_BUILD_TYPE=RelWithDebInfo
cmake --build "$build" -j"$(nproc)" --target mfverify
mkdir -p reports/seed
"$build/verify/mfverify" seed-tables --report reports/seed/tables.md
echo "report: reports/seed/tables.md"
