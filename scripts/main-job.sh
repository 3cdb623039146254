#!/usr/bin/env bash
# Sets everything up and runs the main job: builds MFVerify and runs the default consistency
# suite (mfverify run: every built-in scheme x claimed order x dimension x particle class x
# kernel, the seed paper's Tables 1-4, the stored references, the canaries). Writes
#   reports/default-suite.md        the summary (committed)
#   reports/geometry-suite.md       the interface suite (every interface type), summary
#   reports/seed/tables.md          the seed's tables, cell by cell (committed)
#   reports/seed/index.html, .md    the seed reproduced: Tables 1-4, Figs. 3, 7, 9, 10 (committed)
#   reports/convergence/index.html  the convergence studies of verify/suites/convergence.toml (committed)
#   reports/operators/index.html    the operators of verify/suites/operators.toml: a page per family (committed)
#   build/reports/default-suite.json, .xml   every check (JSON, JUnit)
# Exit code: that of the suite (0 all pass, 1 a check failed, 2 a check could not run).
set -euo pipefail
cd "$(dirname "$0")/.."
./scripts/install-deps.sh
build=${BUILD_DIR:-build}
cmake -S . -B "$build" -DCMAKE_BUILD_TYPE=RelWithDebInfo
cmake --build "$build" -j"$(nproc)" --target mfverify
mkdir -p reports/seed "$build/reports"
"$build/verify/mfverify" seed-tables --report reports/seed/tables.md > /dev/null
"$build/verify/mfverify" report --seed --out reports/seed
"$build/verify/mfverify" report verify/suites/convergence.toml --out reports/convergence --quiet
"$build/verify/mfverify" report verify/suites/operators.toml --out reports/operators --quiet
"$build/verify/mfverify" run verify/suites/geometry.toml --report reports/geometry-suite.md \
  --json "$build/reports/geometry-suite.json" --junit "$build/reports/geometry-suite.xml" > /dev/null
"$build/verify/mfverify" run --report reports/default-suite.md \
  --json "$build/reports/default-suite.json" --junit "$build/reports/default-suite.xml"
