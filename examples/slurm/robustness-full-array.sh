#!/usr/bin/env bash
# A Slurm job array that runs studies/robustness-full.toml as 16 independent shards, one per
# array task, without MPI. Each task resumes its own shard if it was preempted and re-queued.
#   sbatch examples/slurm/robustness-full-array.sh
# When all tasks are done, combine the shards (and replay the kept histories):
#   rths merge results/robustness-full.h5 results/robustness-full.shard-*-of-16.h5 \
#        --study studies/robustness-full.toml
#SBATCH --job-name=rths-full
#SBATCH --array=0-15
#SBATCH --cpus-per-task=4
#SBATCH --mem=4G
#SBATCH --time=01:00:00
#SBATCH --requeue
#SBATCH --output=logs/rths-full-%A_%a.out
set -euo pipefail
SHARDS=16
mkdir -p logs results
rths run studies/robustness-full.toml --shard "${SLURM_ARRAY_TASK_ID}/${SHARDS}" \
     --threads "${SLURM_CPUS_PER_TASK}" --progress log
