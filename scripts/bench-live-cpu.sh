#!/usr/bin/env bash
# The GUI's CPU with a live 8 ms stream (issue 9 section 7): starts pickline-robot-sim on loopback
# with ephemeral ports, runs `pickline --connect ... --live-cpu S` under Xvfb (xcb, the real
# window with the 3D view present), prints its JSON line and stops the simulator.
# Usage: scripts/bench-live-cpu.sh [SECONDS=30]   (PICKLINE_BUILD_DIR as for scripts/build.sh)
set -euo pipefail
root=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
build_dir=${PICKLINE_BUILD_DIR:-$root/build}
seconds=${1:-30}
out=$(mktemp)
"$build_dir/bin/pickline-robot-sim" --dashboard-port 0 --motion-port 0 --feedback-port 0 --epson-port 0 \
  --encoder-port 0 --detections-port 0 >"$out" &
sim=$!
trap 'kill $sim 2>/dev/null; wait $sim 2>/dev/null; rm -f "$out"' EXIT
for _ in $(seq 100); do [[ -s "$out" ]] && break; sleep 0.1; done
port() { python3 -c "import json,sys; print(json.loads(open('$out').readline())['$1'])"; }
spec="host=127.0.0.1,dashboard=$(port dashboard_port),motion=$(port motion_port),feedback=$(port feedback_port)"
spec="$spec,encoder=$(port encoder_port),detections=$(port detections_port)"
QT_QPA_PLATFORM=xcb xvfb-run -a -s "-screen 0 1600x1000x24" "$build_dir/bin/pickline" --connect "$spec" --live-cpu "$seconds" ${PICKLINE_LIVE_SHOTS:+--live-shots "$PICKLINE_LIVE_SHOTS"}
