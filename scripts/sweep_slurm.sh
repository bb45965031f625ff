#!/bin/bash
#SBATCH --job-name=plensim-sweep
#SBATCH --array=0-99                 # N = 100 shards: task K runs shard K/100
#SBATCH --cpus-per-task=32
#SBATCH --mem=16G
#SBATCH --time=00:30:00
#SBATCH --output=logs/sweep_%A_%a.log
#SBATCH --requeue                    # a requeued task resumes its shard
set -euo pipefail
N=100
SWEEP=configs/sweeps/big.yaml
OUT=/scratch/$USER/sweep
plensim sweep "$SWEEP" --out "$OUT/shard_$SLURM_ARRAY_TASK_ID" \
    --shard "$SLURM_ARRAY_TASK_ID/$N" -j "$SLURM_CPUS_PER_TASK" --timeout-s 600 --prune-points
