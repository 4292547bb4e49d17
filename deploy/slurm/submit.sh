#!/bin/sh
# Submits a sweep as a job array of TASKS shards and a merge job that runs after all of them
# succeeded; with --wait (the default here) returns when the merge job has finished.
#
#   DIFFDRIVE=/shared/bin/diffdrive deploy/slurm/submit.sh SWEEP.ron OUT_DIR TASKS [sbatch options...]
#
# Results: OUT_DIR/shard-K/ per task, OUT_DIR/merged/ for the whole sweep.
set -eu
if [ $# -lt 3 ]; then
    echo "usage: DIFFDRIVE=... $0 SWEEP.ron OUT_DIR TASKS [sbatch options...]" >&2
    exit 2
fi
SWEEP=$1; OUT=$2; TASKS=$3; shift 3
: "${DIFFDRIVE:?set DIFFDRIVE to the diffdrive binary}"
here=$(cd "$(dirname "$0")" && pwd)
mkdir -p "$OUT"
export DIFFDRIVE SWEEP OUT
array=$(sbatch --parsable --array=0-$((TASKS - 1)) --export=ALL \
    --output="$OUT/task-%a.log" "$@" "$here/sweep-array.sh")
array=${array%%;*}
echo "array job $array: $TASKS shards of $SWEEP into $OUT"
sbatch --parsable --wait --dependency=afterok:"$array" --kill-on-invalid-dep=yes \
    --export=ALL --output="$OUT/merge.log" "$@" "$here/merge.sh" >/dev/null
echo "merged into $OUT/merged"
