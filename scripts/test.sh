#!/usr/bin/env bash
# README command (2): install what is missing, build everything, run every test.
#  (a) build/ (Release, everything): every test. Widget tests use Qt's offscreen platform; OpenGL
#      (VTK) tests need an X server, so the whole ctest run happens inside xvfb-run.
#  (b) scripts/test-sanitizers.sh: build-asan/ (core + CLI only, no Qt, -O1 -g1) with
#      AddressSanitizer + UndefinedBehaviorSanitizer (-fno-sanitize-recover=all: the first report
#      aborts the process): the core and CLI tests (ctest -L "core|cli"). Property tests run 5 %
#      of their default case counts there (PICKLINE_CASES_SCALE=0.05, never 0 cases; an explicit
#      PICKLINE_CASES still wins). PICKLINE_SANITIZERS=0 skips (b).
#  (c) scripts/fuzz.sh: the link codecs' libFuzzer harnesses (clang, ASan + UBSan) for
#      PICKLINE_FUZZ_SECONDS (60 s) in total. PICKLINE_SKIP_FUZZ=1 skips (c).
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
  bash "$root/scripts/test-sanitizers.sh"
fi

# ---- link codecs: bounded-time libFuzzer run (ASan + UBSan), scripts/fuzz.sh ----------------
# Builds the harnesses of tests/fuzz with clang into build-fuzz/ and fuzzes every codec for its
# share of PICKLINE_FUZZ_SECONDS (default 60 s in total). PICKLINE_SKIP_FUZZ=1 skips it.
if [[ "${PICKLINE_SKIP_FUZZ:-0}" != 1 ]]; then
  bash "$root/scripts/fuzz.sh" "${PICKLINE_FUZZ_SECONDS:-60}"
fi
# ---- end link codecs fuzzing ------------------------------------------------------------------
