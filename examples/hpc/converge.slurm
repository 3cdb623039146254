#!/bin/bash
# A refinement study over many nodes: mfverify converge under srun, one rank per socket and the
# OpenMP threads of the socket inside it. Submit with
#   sbatch --nodes=N examples/hpc/converge.slurm
# after building the MPI build on the cluster (cmake -S . -B build -DMFV_MPI=ON, with the
# cluster's MPI module loaded). Every number of study.json is the same bits for any --nodes.
#
# The lattice is decomposed in slabs along z: each rank needs at least one plane of the finest
# level, and the halo (about 2 support radii of planes per rank) costs little only while a rank
# holds many more planes than that (docs/mpi.md, "Scale").
#SBATCH --job-name=mfverify-converge
#SBATCH --ntasks-per-node=2
#SBATCH --cpus-per-task=16
#SBATCH --time=02:00:00
#SBATCH --output=converge-%j.log
set -euo pipefail
export OMP_NUM_THREADS=${SLURM_CPUS_PER_TASK}
export OMP_PROC_BIND=close OMP_PLACES=cores
MFVERIFY=${MFVERIFY:-./build/verify/mfverify}
# 17 particles per axis at level 0, 257 at level 4 (1.7e7 particles), 1025 at level 6 (1.1e9).
srun --cpu-bind=cores "$MFVERIFY" converge --dim 3 --scheme rsph2 --kernel cubic --count 17 --levels "${LEVELS:-5}" \
  --field "sin(2*x + 0.3)*cos(1.5*y)*exp(0.4*z) + x*y*z" --json study.json --quiet
