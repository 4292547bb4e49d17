#!/bin/sh
# The merge job: joins $OUT/shard-* into $OUT/merged (results.jsonl, summary.csv, figures).
# submit.sh runs it after every array task succeeded (--dependency=afterok).
#SBATCH --job-name=diffdrive-merge
#SBATCH --ntasks=1
#SBATCH --cpus-per-task=1
set -eu
: "${DIFFDRIVE:?set DIFFDRIVE to the diffdrive binary}"
: "${OUT:?set OUT to the results folder}"
exec "$DIFFDRIVE" sweep merge "$OUT"/shard-* --out "$OUT/merged"
