#!/bin/bash
# Merge a thermal-creak sweep once its array job is done:
#
#   sbatch --dependency=afterok:ARRAY_JOB_ID --export=ALL,SWEEP=out/sweep examples/slurm/merge.sbatch
#
# Writes SWEEP/cases.parquet, SWEEP/events.parquet and SWEEP/stats.json. Without an
# accounting database, `afterok` on a job the controller has already purged (MinJobAge,
# default 300 s) is satisfied even if a task failed: cases.parquet's `status` column
# and the array tasks' own outputs are the record of each case.
#SBATCH --job-name=creak-merge
#SBATCH --cpus-per-task=1
#SBATCH --output=slurm-%j-merge.out

set -euo pipefail
: "${SWEEP:?set SWEEP to the sweep folder (sbatch --export=ALL,SWEEP=...)}"
CREAK=${CREAK:-creak}
exec "$CREAK" sweep merge "$SWEEP"
