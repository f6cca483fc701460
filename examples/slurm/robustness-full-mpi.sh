#!/usr/bin/env bash
# The same study over MPI: 8 ranks, each with 4 threads; rank 0 merges the ranks' shards into
# results/robustness-full.h5. Re-submitting after a failure resumes every rank's shard.
#   sbatch examples/slurm/robustness-full-mpi.sh
#SBATCH --job-name=rths-full-mpi
#SBATCH --ntasks=8
#SBATCH --cpus-per-task=4
#SBATCH --time=01:00:00
#SBATCH --output=logs/rths-full-mpi-%j.out
set -euo pipefail
mkdir -p logs results
srun --cpu-bind=cores rths run studies/robustness-full.toml --threads "${SLURM_CPUS_PER_TASK}" --progress log
