#!/bin/bash
# A Slurm job array: one shard of the sweep per array task, then `sweep-merge` once all have finished.
#   sbatch docs/cluster/sweep.slurm                 # the 8 shards
#   sbatch --array=3 docs/cluster/sweep.slurm       # shard 3 again (cancelled or failed): it resumes
#   sbatch --dependency=afterok:JOBID --wrap "mecanum-mrac sweep-merge sweeps/k-lambda"
# SHARDS must be the length of --array=0-(SHARDS-1), so that --shard I/SHARDS covers every point exactly
# once. It is not $SLURM_ARRAY_TASK_COUNT, which is 1 when a single index is submitted again.
#SBATCH --job-name=mrac-sweep
#SBATCH --array=0-7
#SBATCH --cpus-per-task=4
#SBATCH --time=00:30:00
set -euo pipefail
SHARDS=8
mecanum-mrac sweep -s paper-slope \
  --vary 'controller.k[*]=lin:20:200:20' --vary 'controller.lambda[*]=log:0.1:2:20' \
  --jobs "$SLURM_CPUS_PER_TASK" \
  --shard "$SLURM_ARRAY_TASK_ID/$SHARDS" --resume \
  --out sweeps/k-lambda
