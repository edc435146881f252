#!/usr/bin/env bash
# Sets up and starts a one-node Slurm on this machine (munged, slurmctld, slurmd on localhost)
# from scripts/slurm-local/slurm.conf, for running scripts/shards.sbatch (docs/sharding.md).
# Run as root on Debian 12. Optional: nothing else in Pickline (build, tests, CI) needs Slurm.
#   sudo bash scripts/slurm-local/start.sh   # installs slurm-wlm, slurm-client, munge if missing
#                                            # (scripts/install-deps.sh: also any other missing package)
#   ... sbatch ... (see scripts/shards.sbatch)
#   sudo bash scripts/slurm-local/stop.sh
# It overwrites /etc/slurm/slurm.conf: do not run it on a machine that belongs to a real cluster.
set -euo pipefail
here=$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)
[[ $(id -u) == 0 ]] || { echo "start.sh: must run as root" >&2; exit 1; }

# slurm-wlm, slurm-client and munge: the opt-in part of the one package list.
PICKLINE_WITH_SLURM=1 bash "$here/../install-deps.sh"

# The CPUs the node offers must not exceed the machine's (slurmd would drain the node).
cpus=$(grep -oP '^NodeName=.*\bCPUs=\K[0-9]+' "$here/slurm.conf")
if (( cpus > $(nproc) )); then echo "start.sh: slurm.conf says CPUs=$cpus, this machine has $(nproc)" >&2; exit 1; fi

install -m 644 "$here/slurm.conf" /etc/slurm/slurm.conf
install -d -o slurm -g slurm -m 755 /var/spool/slurmctld /var/log/slurm-local /run/slurm-local
install -d -o root -g root -m 755 /var/spool/slurmd
install -d -o munge -g munge -m 700 /etc/munge /var/lib/munge /var/log/munge
install -d -o munge -g munge -m 755 /run/munge

if [[ ! -s /etc/munge/munge.key ]]; then
  dd if=/dev/urandom of=/etc/munge/munge.key bs=1 count=1024 status=none
fi
chown munge:munge /etc/munge/munge.key
chmod 400 /etc/munge/munge.key

running() { [[ -s $1 ]] && kill -0 "$(cat "$1")" 2>/dev/null; }

running /run/munge/munged.pid || runuser -u munge -- /usr/sbin/munged
munge -n | unmunge >/dev/null   # the credential round trip slurmctld and slurmd rely on
running /run/slurm-local/slurmctld.pid || /usr/sbin/slurmctld
running /run/slurm-local/slurmd.pid || /usr/sbin/slurmd -N localhost

# Wait until the node takes jobs.
for _ in $(seq 30); do
  state=$(sinfo -h -N -n localhost -o %T 2>/dev/null || true)
  if [[ $state == idle* || $state == mixed* || $state == allocated* ]]; then
    sinfo
    exit 0
  fi
  sleep 1
done
echo "start.sh: node not ready (state '${state:-?}'); see /var/log/slurm-local/*.log" >&2
exit 1
