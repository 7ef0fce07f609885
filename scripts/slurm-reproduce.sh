#!/bin/bash
# Run a slipmap study as a SLURM job array, one shard per task, then merge.
#
#   sbatch scripts/slurm-reproduce.sh study.toml          # submits the array (10 shards)
#   # when it has finished (or: sbatch --dependency=afterok:<jobid> --wrap "...")
#   slipmap merge shards/* --out results
#
#SBATCH --job-name=slipmap-study
#SBATCH --array=0-9
#SBATCH --cpus-per-task=4
#SBATCH --time=01:00:00
#SBATCH --output=shards/slurm-%A_%a.log
set -euo pipefail
config=${1:?usage: sbatch scripts/slurm-reproduce.sh STUDY.toml}
count=${SLURM_ARRAY_TASK_COUNT:?run with sbatch --array}
index=${SLURM_ARRAY_TASK_ID:?run with sbatch --array}
mkdir -p shards
# --resume: a task that was preempted and requeued continues where it stopped.
slipmap --threads "${SLURM_CPUS_PER_TASK:-1}" reproduce --config "$config" \
    --shard "$index/$count" --out "shards/$index" --resume --quiet
