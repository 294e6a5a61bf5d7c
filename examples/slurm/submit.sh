#!/bin/bash
# Submit a planned sweep as a Slurm job array of TASKS shards and a dependent merge job.
#
#   examples/slurm/submit.sh SWEEP TASKS [--wait]
#
# CREAK (default `creak`) names the binary the jobs run. With --wait the script returns
# when the merge job has finished, with its exit status.
set -euo pipefail
sweep=${1:?usage: submit.sh SWEEP TASKS [--wait]}
tasks=${2:?usage: submit.sh SWEEP TASKS [--wait]}
wait_flag=()
[ "${3:-}" = --wait ] && wait_flag=(--wait)
here=$(cd "$(dirname "$0")" && pwd)
export SWEEP="$sweep" CREAK="${CREAK:-creak}"
array=$(sbatch --parsable --array=0-$((tasks - 1)) --export=ALL "$here/sweep.sbatch")
array=${array%%;*}
echo "array job $array: $tasks shards of $sweep"
sbatch "${wait_flag[@]}" --dependency=afterok:"$array" --export=ALL "$here/merge.sbatch"
