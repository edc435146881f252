#!/usr/bin/env bash
# Slurm array job: one task per shard of `pickline-cli sweep` or of `optimize`'s grid
# (docs/sharding.md). Not run on the development machine (no Slurm there); written for a cluster
# where pickline-cli is installed or built on a shared file system.
#
#   # 8 shards of a sweep, then the merge once every task has succeeded (Slurm does not create
#   # the log directory: make parts/ first):
#   mkdir -p parts
#   export PICKLINE_CLI=$PWD/build/bin/pickline-cli
#   export PICKLINE_ARGS="--F 300,400,500,600,700 --amax 1000,1500,2000,3000 --jmax 15000,30000,60000 --vc 100,150"
#   job=$(sbatch --parsable --array=1-8 scripts/shards.sbatch sweep)
#   sbatch --dependency=afterok:$job --wrap "$PICKLINE_CLI sweep-merge parts/sweep_*.csv --out sweep.csv"
#
#   # optimize: the shards evaluate the grid, the merge and the search run afterwards
#   export PICKLINE_ARGS="--count 300 --levels 4"
#   job=$(sbatch --parsable --array=1-8 scripts/shards.sbatch optimize)
#   sbatch --dependency=afterok:$job --wrap "$PICKLINE_CLI sweep-merge parts/optimize_*.csv --out grid.csv && \
#     $PICKLINE_CLI optimize $PICKLINE_ARGS --grid grid.csv --maximize-rate --out-cell best.json > optimize.json"
#
# The array must be 1-N with step 1 (N = SLURM_ARRAY_TASK_COUNT shards). The shards are
# deterministic: the merged file is byte-identical to one run on one machine, whatever node ran
# which shard; sweep-merge refuses a set with a missing, duplicate or foreign part.
#SBATCH --job-name=pickline-shards
#SBATCH --cpus-per-task=2
#SBATCH --mem=1G
#SBATCH --time=01:00:00
#SBATCH --output=parts/slurm_%A_%a.log
set -euo pipefail

mode=${1:?usage: sbatch --array=1-N scripts/shards.sbatch sweep|optimize}
cli=${PICKLINE_CLI:-pickline-cli}
k=${SLURM_ARRAY_TASK_ID:?not inside a Slurm array job}
n=${SLURM_ARRAY_TASK_COUNT:?not inside a Slurm array job}
threads=${SLURM_CPUS_PER_TASK:-1}
# PICKLINE_ARGS is split on spaces (no quoting inside it).
read -r -a args <<<"${PICKLINE_ARGS:-}"
mkdir -p parts

case "$mode" in
  sweep) exec "$cli" sweep "${args[@]}" --threads "$threads" --shard "$k/$n" --out "parts/sweep_$k.csv" ;;
  optimize) exec "$cli" optimize "${args[@]}" --threads "$threads" --shard "$k/$n" --grid-out "parts/optimize_$k.csv" ;;
  *) echo "shards.sbatch: mode must be sweep or optimize, got '$mode'" >&2; exit 2 ;;
esac
