#!/bin/sh
# One task of a sweep job array: runs shard $SLURM_ARRAY_TASK_ID of $SLURM_ARRAY_TASK_COUNT
# into its own folder under $OUT (on storage every node sees).
#
# Submit with submit.sh, or by hand:
#   sbatch --array=0-15 --export=ALL,DIFFDRIVE=/shared/bin/diffdrive,SWEEP=/shared/cg-vs-grip.ron,OUT=/shared/runs/cg deploy/slurm/sweep-array.sh
# Each task resumes its folder if it is re-run (only the missing cases run).
#SBATCH --job-name=diffdrive-sweep
#SBATCH --ntasks=1
#SBATCH --cpus-per-task=1
set -eu
: "${DIFFDRIVE:?set DIFFDRIVE to the diffdrive binary}"
: "${SWEEP:?set SWEEP to the sweep file}"
: "${OUT:?set OUT to the results folder}"
: "${SLURM_ARRAY_TASK_ID:?run this as a job array (sbatch --array=0-N)}"
: "${SLURM_ARRAY_TASK_COUNT:?run this as a job array (sbatch --array=0-N)}"
exec "$DIFFDRIVE" sweep "$SWEEP" \
    --out "$OUT/shard-$SLURM_ARRAY_TASK_ID" \
    --shard "$SLURM_ARRAY_TASK_ID/$SLURM_ARRAY_TASK_COUNT" \
    --jobs "${SLURM_CPUS_PER_TASK:-1}" --quiet
