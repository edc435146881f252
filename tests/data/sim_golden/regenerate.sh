#!/usr/bin/env bash
# Rewrites the golden outputs of cases.txt with the given pickline-cli binary:
#   tests/data/sim_golden/regenerate.sh /path/to/pickline-cli
# Only do this when a change of the simulation's results is intended (and say so in the commit).
set -euo pipefail
cli=${1:?usage: regenerate.sh PICKLINE_CLI}
dir=$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)
while read -r name args; do
  [[ -z "$name" || "$name" == \#* ]] && continue
  args=${args//@CELLS@/$dir/cells}
  # shellcheck disable=SC2086
  "$cli" simulate $args --events "$dir/$name.events.csv" >"$dir/$name.json"
  # The cell path differs between machines; the JSON holds the cell's name, not its path.
done <"$dir/cases.txt"
