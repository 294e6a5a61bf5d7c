#!/usr/bin/env bash
# Stop the private Slurm that .ci/slurm-up.sh started in DIR, by the PIDs it recorded
# (slurmd, slurmctld, then munged); waits up to 10 s for each, then kills it.
set -uo pipefail

dir=${1:?usage: slurm-down.sh DIR}
[ -d "$dir" ] || { echo "slurm-down: no folder $dir" >&2; exit 1; }

for d in slurmd slurmctld munged; do
  pidfile="$dir/$d.pid"
  [ -s "$pidfile" ] || continue
  pid=$(cat "$pidfile")
  if kill -0 "$pid" 2>/dev/null; then
    kill -TERM "$pid" 2>/dev/null
    for _ in $(seq 1 50); do
      kill -0 "$pid" 2>/dev/null || break
      sleep 0.2
    done
    kill -0 "$pid" 2>/dev/null && kill -KILL "$pid" 2>/dev/null
  fi
  rm -f "$pidfile"
done
exit 0
