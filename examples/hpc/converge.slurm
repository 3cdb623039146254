#!/bin/bash
# A refinement study over many nodes: mfverify converge under srun, one rank per socket and the
# OpenMP threads of the socket inside it. Submit with
#   sbatch --nodes=N examples/hpc/converge.slurm
# after building the MPI build on the cluster (cmake -S . -B build -DMFV_MPI=ON, with the
# cluster's MPI module loaded). Every number of study.json is the same bits for any --nodes.
#
# The lattice is decomposed in slabs along z, each rank with a halo of up to 10 planes (2 support
# radii and the perturbation): a rank gains only while it holds many more planes of the finest
# level than that, about 100 ranks for 1025^3 (docs/mpi.md, "Scale"). Memory: about 1 kB per own
# particle, 17 GB per rank for 1025^3 on 64 ranks; ask for it with --mem where nodes are shared.
# The memory line on stderr ("memory: ... on rank 0 of N") shows that srun started N ranks of one
# job: if it says "of 1" on every task, srun's MPI plugin is not the one the build's MPI expects
# (try srun --mpi=pmix, or the site's mpirun).
#SBATCH --job-name=mfverify-converge
#SBATCH --ntasks-per-node=2
#SBATCH --cpus-per-task=16     # the cores of one socket (two sockets per node here)
#SBATCH --time=02:00:00
#SBATCH --output=converge-%j.log
set -euo pipefail
export OMP_NUM_THREADS=${SLURM_CPUS_PER_TASK}
export OMP_PROC_BIND=close OMP_PLACES=cores
MFVERIFY=${MFVERIFY:-./build/verify/mfverify}
# 17 particles per axis at level 0, 257 at level 4 (1.7e7 particles), 1025 at level 6 (1.1e9).
# (srun does not inherit --cpus-per-task from sbatch in some Slurm releases: given again.)
srun --cpus-per-task="${SLURM_CPUS_PER_TASK}" --cpu-bind=cores "$MFVERIFY" converge --dim 3 --scheme rsph2 --kernel cubic \
  --count 17 --levels "${LEVELS:-5}" --field "sin(2*x + 0.3)*cos(1.5*y)*exp(0.4*z) + x*y*z" --json study.json
