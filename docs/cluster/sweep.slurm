#!/bin/bash
# A Slurm job array: one shard of the sweep per array task, then `sweep-merge` once all have finished.
#   sbatch docs/cluster/sweep.slurm            # the 8 shards
#   sbatch --dependency=afterok:JOBID --wrap "mecanum-mrac sweep-merge sweeps/k-lambda"
# Task IDs must run 0..N-1 so that --shard I/N covers every point exactly once.
#SBATCH --job-name=mrac-sweep
#SBATCH --array=0-7
#SBATCH --cpus-per-task=4
#SBATCH --time=00:30:00
set -euo pipefail
mecanum-mrac sweep -s paper-slope \
  --vary 'controller.k[*]=lin:20:200:20' --vary 'controller.lambda[*]=log:0.1:2:20' \
  --jobs "$SLURM_CPUS_PER_TASK" \
  --shard "$SLURM_ARRAY_TASK_ID/$SLURM_ARRAY_TASK_COUNT" \
  --out sweeps/k-lambda
