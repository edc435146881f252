#!/usr/bin/env bash
# README command (2): install what is missing, build everything, run every test.
#  (a) build/ (Release, everything): every test. Widget tests use Qt's offscreen platform; OpenGL
#      (VTK) tests need an X server, so the whole ctest run happens inside xvfb-run.
#  (b) build-asan/ (RelWithDebInfo, core + CLI only, PICKLINE_BUILD_GUI=OFF, no benchmarks) with
#      AddressSanitizer + UndefinedBehaviorSanitizer (-fno-sanitize-recover=all: the first report
#      aborts the process): the core and CLI tests (ctest -L "core|cli"). Property tests run 5 %
#      of their default case counts there (PICKLINE_CASES_SCALE=0.05, never 0 cases; an explicit
#      PICKLINE_CASES still wins). PICKLINE_SANITIZERS=0 skips (b).
# Benchmarks are built but not run (cmake --build build --target bench).
set -euo pipefail
root=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
bash "$root/scripts/install-deps.sh"
bash "$root/scripts/build.sh"
build_dir=${PICKLINE_BUILD_DIR:-$root/build}
(
  cd "$build_dir"
  xvfb-run -a -s "-screen 0 1600x1000x24" \
    ctest --output-on-failure --timeout 900 -j "${PICKLINE_JOBS:-2}" "$@"
)

if [[ "${PICKLINE_SANITIZERS:-1}" != 0 ]]; then
  asan_dir=${PICKLINE_ASAN_BUILD_DIR:-$root/build-asan}
  start=$(date +%s)
  PICKLINE_BUILD_DIR="$asan_dir" PICKLINE_BUILD_TYPE=RelWithDebInfo \
    PICKLINE_CMAKE_ARGS="-DPICKLINE_BUILD_GUI=OFF -DPICKLINE_BUILD_BENCHMARK=OFF -DPICKLINE_SANITIZE=address,undefined" \
    bash "$root/scripts/build.sh"
  built=$(date +%s)
  (
    cd "$asan_dir"
    export ASAN_OPTIONS=${ASAN_OPTIONS:-abort_on_error=1:detect_leaks=1:detect_stack_use_after_return=1}
    export UBSAN_OPTIONS=${UBSAN_OPTIONS:-abort_on_error=1:halt_on_error=1:print_stacktrace=1}
    export PICKLINE_CASES_SCALE=${PICKLINE_CASES_SCALE:-0.05}
    ctest --output-on-failure --timeout 900 -j "${PICKLINE_JOBS:-2}" -L "core|cli" "$@"
  )
  echo "sanitizer run (build-asan): build $((built - start)) s, tests $(($(date +%s) - built)) s"
fi
