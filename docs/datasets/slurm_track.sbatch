#!/bin/bash
# A Slurm job array that tracks a whole dataset with mbtrack (docs/datasets.md): task I of N
# tracks shard I/N of the manifest. Submit with `sbatch slurm_track.sbatch`; resubmitting after
# a failure or pre-emption redoes only the unfinished sequences (--resume).
#SBATCH --job-name=mbtrack-dataset
#SBATCH --array=1-16
#SBATCH --cpus-per-task=2
#SBATCH --mem=2G
#SBATCH --time=04:00:00
#SBATCH --requeue
#SBATCH --output=logs/mbtrack-%A_%a.out
set -euo pipefail
MANIFEST=${MANIFEST:-/data/hands/list.txt}
OUT=${OUT:-/data/hands/runs}
srun mbtrack track --manifest "$MANIFEST" --out "$OUT" \
  --shard "${SLURM_ARRAY_TASK_ID}/${SLURM_ARRAY_TASK_COUNT}" --resume \
  --threads "${SLURM_CPUS_PER_TASK}" --seed 1
