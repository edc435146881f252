#!/usr/bin/env bash
# Part (b) of README command (2), also on its own: the core and CLI tests under AddressSanitizer +
# UndefinedBehaviorSanitizer (issue 8, section 6).
#
# Build: ${PICKLINE_ASAN_BUILD_DIR:-build-asan}, core + CLI without Qt (PICKLINE_BUILD_GUI=OFF, no
# benchmarks), -fsanitize=address,undefined -fno-sanitize-recover=all (the first report aborts the
# process), -O1 -g1: the optimisation ASan recommends and line tables for the reports, which
# compiles about twice as fast as RelWithDebInfo (-O2 -g). Only the targets the tests need are built
# (pickline_cli, pickline_core_<area>_tests, pickline_cli_tests), not the Qt link layer.
# Tests: ctest -L "core|cli". Property tests run 5 % of their default case counts
# (PICKLINE_CASES_SCALE=0.05, never 0 cases; an explicit PICKLINE_CASES still wins); the CLI
# option-fuzz tests try 4 of the 23 bad values on each option (a different 4 on each; all of them
# in the Release run) and 2 of the 4 maybe-valid ones (-5, -1, -0, 0). Leak checking is on.
# Prints the build and test times at the end. Extra arguments go to ctest (e.g. -R Cli).
set -euo pipefail
root=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
asan_dir=${PICKLINE_ASAN_BUILD_DIR:-$root/build-asan}
jobs=${PICKLINE_JOBS:-2}
start=$(date +%s)
if [[ ! -f "$asan_dir/build.ninja" ]]; then
  launcher=()
  if command -v ccache >/dev/null 2>&1; then launcher=(-DCMAKE_CXX_COMPILER_LAUNCHER=ccache -DCMAKE_C_COMPILER_LAUNCHER=ccache); fi
  cmake -S "$root" -B "$asan_dir" -G Ninja -DCMAKE_BUILD_TYPE=RelWithDebInfo \
    "-DCMAKE_CXX_FLAGS_RELWITHDEBINFO=-O1 -g1 -DNDEBUG" "-DCMAKE_C_FLAGS_RELWITHDEBINFO=-O1 -g1 -DNDEBUG" \
    -DPICKLINE_BUILD_GUI=OFF -DPICKLINE_BUILD_BENCHMARK=OFF -DPICKLINE_SANITIZE=address,undefined \
    "${launcher[@]}" >/dev/null
fi
mapfile -t targets < <(ninja -C "$asan_dir" -t targets all |
  sed -n 's/^\(pickline_cli\|pickline_cli_tests\|pickline_core_[a-z0-9_]*_tests\): phony$/\1/p' | sort -u)
cmake --build "$asan_dir" -j "$jobs" --target "${targets[@]}"
built=$(date +%s)
(
  cd "$asan_dir"
  export ASAN_OPTIONS=${ASAN_OPTIONS:-abort_on_error=1:detect_leaks=1:detect_stack_use_after_return=1}
  export UBSAN_OPTIONS=${UBSAN_OPTIONS:-abort_on_error=1:halt_on_error=1:print_stacktrace=1}
  export PICKLINE_CASES_SCALE=${PICKLINE_CASES_SCALE:-0.05}
  # Three vision tests render and detect 900+ full 1280x1024 frames each; under the sanitizers they
  # took 6 of the block's 11 minutes (135, 129, 113 s against 16 s in the Release run). Their code
  # paths (renderer, detector, tracker, calibration) run here in the shorter vision tests; the three
  # themselves run in the Release ctest of scripts/test.sh.
  # Likewise three optimize tests that run a full design grid several times over (71, 71 and 50 s
  # here, 9, 7 and 3 s in the Release run): the optimizer, its threads and its shards run here in
  # the other CliOptimize tests and in ThroughputOptimizer.*.
  heavy='^(StreamEvaluation\.ShortStreamsOfEveryKind|CliSimulateVision\.VisionIsTheCameraOfTheLineSimulation|ObserveStream\.TheLineSimulationsStreamAsVisionReportsIt'
  heavy+='|CliOptimize\.ShardedGridMergedGivesTheSingleRunsGridAndResult|CliOptimize\.DeterministicForAnyThreadCount|CliOptimize\.LowerTargetsNeedLowerOrEqualWear)$'
  ctest --output-on-failure --timeout 900 -j "$jobs" -L "core|cli" -E "$heavy" "$@"
)
echo "sanitizer run ($asan_dir): build $((built - start)) s, tests $(($(date +%s) - built)) s"
