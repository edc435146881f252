#!/usr/bin/env bash
# Bounded-time libFuzzer run of every link codec harness (tests/fuzz/*_fuzz.cpp) under ASan and
# UBSan. Usage: scripts/fuzz.sh [SECONDS]  -- the total budget (default 60), split evenly over
# the harnesses. Builds with clang into ${PICKLINE_FUZZ_BUILD_DIR:-build-fuzz}; the corpus grows
# in that folder between runs (seeds: tests/fuzz/corpus/<harness>/). Exit status 1 and the
# crashing input's path when a harness finds a crash, a leak or a failed property.
set -euo pipefail
root=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
seconds=${1:-60}
build_dir=${PICKLINE_FUZZ_BUILD_DIR:-$root/build-fuzz}
if [[ ! -f "$build_dir/build.ninja" ]]; then
  launcher=()
  if command -v ccache >/dev/null 2>&1; then launcher=(-DCMAKE_CXX_COMPILER_LAUNCHER=ccache -DCMAKE_C_COMPILER_LAUNCHER=ccache); fi
  cmake -S "$root" -B "$build_dir" -G Ninja -DCMAKE_BUILD_TYPE=None -DCMAKE_CXX_FLAGS="-O1 -gline-tables-only" \
    -DCMAKE_C_COMPILER=clang -DCMAKE_CXX_COMPILER=clang++ "${launcher[@]}" \
    -DPICKLINE_BUILD_FUZZ=ON -DPICKLINE_BUILD_GUI=OFF -DPICKLINE_BUILD_TESTS=OFF -DPICKLINE_BUILD_BENCHMARK=OFF >/dev/null
fi
cmake --build "$build_dir" -j "${PICKLINE_JOBS:-2}" --target fuzz_harnesses
harnesses=("$build_dir"/fuzz/pickline_*_fuzz)
per=$(( seconds / ${#harnesses[@]} ))
(( per >= 1 )) || per=1
status=0
for h in "${harnesses[@]}"; do
  name=$(basename "$h"); name=${name#pickline_}; name=${name%_fuzz}
  corpus="$build_dir/corpus/$name"; mkdir -p "$corpus" "$build_dir/crashes"
  seeds=()
  [[ -d "$root/tests/fuzz/corpus/$name" ]] && seeds=("$root/tests/fuzz/corpus/$name")
  log="$build_dir/$name.log"
  if "$h" -max_total_time="$per" -timeout=10 -rss_limit_mb=2048 -max_len=8192 -print_final_stats=1 \
       -artifact_prefix="$build_dir/crashes/$name-" "$corpus" "${seeds[@]}" >"$log" 2>&1; then
    runs=$(grep -E '^stat::number_of_executed_units' "$log" | awk '{print $2}')
    echo "fuzz: $name ok (${per} s, ${runs:-?} inputs, corpus $(ls "$corpus" | wc -l))"
  else
    echo "fuzz: $name FAILED, see $log"; tail -n 30 "$log"; status=1
  fi
done
exit $status
