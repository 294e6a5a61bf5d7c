#!/bin/bash
# One shard of a thermal-creak sweep per Slurm array task.
#
#   sbatch --array=0-7 --export=ALL,SWEEP=out/sweep examples/slurm/sweep.sbatch
#
# Task I of N runs the cases k with k % N == I (`creak sweep run` reads
# SLURM_ARRAY_TASK_ID, SLURM_ARRAY_TASK_MIN and SLURM_ARRAY_TASK_COUNT itself) on
# SLURM_CPUS_PER_TASK threads. The sweep folder must be on a file system every node sees.
# A rerun of the same array skips the complete cases and reruns failed or interrupted
# ones. The task's exit status is creak's: 0, or 100 + the number of failed cases.
#SBATCH --job-name=creak-sweep
#SBATCH --cpus-per-task=1
#SBATCH --output=slurm-%A_%a.out

set -euo pipefail
: "${SWEEP:?set SWEEP to the sweep folder (sbatch --export=ALL,SWEEP=...)}"
CREAK=${CREAK:-creak}
echo "task ${SLURM_ARRAY_TASK_ID} of ${SLURM_ARRAY_TASK_COUNT} on $(hostname): ${SWEEP}"
exec "$CREAK" sweep run "$SWEEP" --quiet
