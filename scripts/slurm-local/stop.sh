#!/usr/bin/env bash
# Stops the one-node Slurm that scripts/slurm-local/start.sh started (slurmd, slurmctld, munged),
# each by the pid in its pid file. Running and queued jobs are lost.
set -uo pipefail
[[ $(id -u) == 0 ]] || { echo "stop.sh: must run as root" >&2; exit 1; }
for pidfile in /run/slurm-local/slurmd.pid /run/slurm-local/slurmctld.pid /run/munge/munged.pid; do
  [[ -s $pidfile ]] || continue
  pid=$(cat "$pidfile")
  kill -0 "$pid" 2>/dev/null || continue
  kill -TERM "$pid"
  for _ in $(seq 20); do kill -0 "$pid" 2>/dev/null || break; sleep 0.5; done
  if kill -0 "$pid" 2>/dev/null; then echo "stop.sh: $pidfile ($pid) still running" >&2; else echo "stopped $pidfile ($pid)"; fi
done
