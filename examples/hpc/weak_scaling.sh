#!/bin/sh
# Weak scaling of a decomposed 3D study: the same particles per rank on P ranks. Writes a suite
# whose lattice is 17 x 17 x (8 P + 1) at level 0 (P slabs of 8 planes: the finest level of
# LEVELS has 2^(LEVELS-1) 8 planes per rank) and runs it on P ranks; compare the wall times of
# several P. Any launcher: MPIEXEC="srun" examples/hpc/weak_scaling.sh 64 5.
#
#   examples/hpc/weak_scaling.sh P [LEVELS] [MFVERIFY]
set -eu
P=${1:?usage: weak_scaling.sh P [LEVELS] [MFVERIFY]}
LEVELS=${2:-3}
MFVERIFY=${3:-build/verify/mfverify}
MPIEXEC=${MPIEXEC:-mpiexec}
ROOT=$(cd "$(dirname "$0")/../.." && pwd)
SUITE=weak-$P.toml
cat > "$SUITE" <<TOML
name = "weak-$P"
tolerances = "$ROOT/reference/tolerances.toml"
[[case]]
name = "slabs"
generator = "lattice"
dimension = 3
count = [17, 17, $((8 * P + 1))]
dx = 0.0625
perturbation = 0.2
seed = 17
kernels = ["cubic"]
support_over_dx = 3.2
[[scheme]]
name = "rsph2"
[[check]]
type = "convergence"
levels = $LEVELS
field = "sin(2*x + 0.3)*cos(1.5*y)*exp(0.4*z) + x*y*z"
TOML
# The verdicts are not the point (few levels: orders still arriving); the time is.
$MPIEXEC -n "$P" "$MFVERIFY" run "$SUITE" --quiet --json "weak-$P.json" || true
