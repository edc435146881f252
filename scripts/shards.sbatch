#!/usr/bin/env bash
# Slurm array job: one task per shard of `pickline-cli sweep` or of `optimize`'s grid
# (docs/sharding.md). Run for real with Slurm 22.05.8 on a one-node Slurm on the development
# machine (scripts/slurm-local/start.sh); on a cluster, pickline-cli must be installed or built on
# a file system every node sees, and the jobs must be submitted from a directory they all see.
#
#   # 8 shards of a sweep, then the merge once every task has succeeded:
#   export PICKLINE_CLI=$PWD/build/bin/pickline-cli
#   export PICKLINE_ARGS="--F 300,400,500,600,700 --amax 1000,1500,2000,3000 --jmax 15000,30000,60000 --vc 100,150"
#   job=$(sbatch --parsable --array=1-8 scripts/shards.sbatch sweep)
#   sbatch --dependency=afterok:$job --kill-on-invalid-dep=yes \
#     --wrap "$PICKLINE_CLI sweep-merge parts/sweep_*.csv --out sweep.csv"
#
#   # optimize: the shards evaluate the grid, the merge and the search run afterwards
#   export PICKLINE_ARGS="--count 300 --levels 4"
#   job=$(sbatch --parsable --array=1-8 scripts/shards.sbatch optimize)
#   sbatch --dependency=afterok:$job --kill-on-invalid-dep=yes \
#     --wrap "$PICKLINE_CLI sweep-merge parts/optimize_*.csv --out grid.csv && \
#       $PICKLINE_CLI optimize $PICKLINE_ARGS --grid grid.csv --maximize-rate --out-cell best.json > optimize.json"
#
# The array must be 1-N with step 1 (N = SLURM_ARRAY_TASK_COUNT shards); a step or an offset is
# refused. The shards are deterministic: the merged file is byte-identical to one run on one
# machine, whatever node ran which shard; sweep-merge refuses a set with a missing, duplicate or
# foreign part (so stale parts of another run in parts/ make the merge fail, never merge wrong).
# PICKLINE_CLI and PICKLINE_ARGS reach the tasks through sbatch's default --export=ALL.
# --kill-on-invalid-dep=yes cancels the merge when a shard fails (otherwise it stays pending with
# reason DependencyNeverSatisfied). Each task writes its part to parts/ and its log (the
# elapsed time, from --timing) to shards_<array job>_<task>.log in the submit directory: Slurm
# opens the log before the script runs and does not create directories, so a log path inside a
# missing directory makes every task fail (state FAILED, exit code 0:53) without a log.
#SBATCH --job-name=pickline-shards
#SBATCH --cpus-per-task=2
#SBATCH --mem=1G
#SBATCH --time=01:00:00
#SBATCH --output=shards_%A_%a.log
set -euo pipefail

mode=${1:?usage: sbatch --array=1-N scripts/shards.sbatch sweep|optimize}
cli=${PICKLINE_CLI:-pickline-cli}
k=${SLURM_ARRAY_TASK_ID:?not inside a Slurm array job}
n=${SLURM_ARRAY_TASK_COUNT:?not inside a Slurm array job}
if [[ ${SLURM_ARRAY_TASK_MIN:-1} != 1 || ${SLURM_ARRAY_TASK_STEP:-1} != 1 || ${SLURM_ARRAY_TASK_MAX:-$n} != "$n" ]]; then
  echo "shards.sbatch: the array must be 1-N with step 1, got ${SLURM_ARRAY_TASK_MIN}-${SLURM_ARRAY_TASK_MAX}:${SLURM_ARRAY_TASK_STEP}" >&2
  exit 2
fi
threads=${SLURM_CPUS_PER_TASK:-1}
# PICKLINE_ARGS is split on spaces (no quoting inside it).
read -r -a args <<<"${PICKLINE_ARGS:-}"
mkdir -p parts
echo "shards.sbatch: $mode shard $k/$n on $(hostname) with $threads threads, job ${SLURM_ARRAY_JOB_ID}_$k"

case "$mode" in
  sweep) exec "$cli" sweep "${args[@]}" --threads "$threads" --shard "$k/$n" --out "parts/sweep_$k.csv" --timing ;;
  optimize) exec "$cli" optimize "${args[@]}" --threads "$threads" --shard "$k/$n" --grid-out "parts/optimize_$k.csv" --timing ;;
  *) echo "shards.sbatch: mode must be sweep or optimize, got '$mode'" >&2; exit 2 ;;
esac
