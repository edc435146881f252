#!/usr/bin/env bash
# The Dashboard's redraw time with a live 8 ms feedback (issue 10 section 6): starts
# pickline-robot-sim on loopback with ephemeral ports (--time-scale K, 20 workpieces per minute),
# runs `pickline --connect ... --bench-dashboard S --time-scale K` under Xvfb (xcb, the real
# window), prints its JSON line and stops the simulator. With PICKLINE_DASHBOARD_SHOTS=DIR the
# window is saved twice; with PICKLINE_DASHBOARD_FAULTS=1 the simulator gets an alarm (SimFault
# alarm,-2: a collision, a built-in text) at 50 % of the run and loses the encoder (down,encoder,600) at 70 %, so that the second
# picture shows the alarm, the held line and the banner.
# Usage: scripts/bench-dashboard.sh [SECONDS=20] [K=10]   (PICKLINE_BUILD_DIR as for scripts/build.sh)
set -euo pipefail
root=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
build_dir=${PICKLINE_BUILD_DIR:-$root/build}
seconds=${1:-20}
k=${2:-10}
out=$(mktemp)
"$build_dir/bin/pickline-robot-sim" --dashboard-port 0 --motion-port 0 --feedback-port 0 --epson-port 0 \
  --encoder-port 0 --detections-port 0 --time-scale "$k" --rate 20 --count 100000 --stream-start enable >"$out" &
sim=$!
trap 'kill $sim 2>/dev/null; wait $sim 2>/dev/null; rm -f "$out"' EXIT
for _ in $(seq 100); do [[ -s "$out" ]] && break; sleep 0.1; done
port() { python3 -c "import json,sys; print(json.loads(open('$out').readline())['$1'])"; }
spec="host=127.0.0.1,dashboard=$(port dashboard_port),motion=$(port motion_port),feedback=$(port feedback_port)"
spec="$spec,encoder=$(port encoder_port),detections=$(port detections_port)"
if [[ -n "${PICKLINE_DASHBOARD_FAULTS:-}" ]]; then
  # The line needs a few seconds to start (GUI, connect, enable, home): faults after that, on one
  # connection to the simulator's dashboard port.
  python3 - "$(port dashboard_port)" "$seconds" <<'PY' &
import socket, sys, time
port, seconds = int(sys.argv[1]), float(sys.argv[2])
t0 = time.time()
s = None
for spec, at in (("SimFault(alarm,-2)", 4 + 0.5 * seconds), ("SimFault(down,encoder,600)", 4 + 0.7 * seconds)):
    time.sleep(max(0.0, t0 + at - time.time()))
    s = s or socket.create_connection(("127.0.0.1", port))
    s.sendall(spec.encode())
    print("fault:", spec, s.recv(100).decode(errors="replace"), file=sys.stderr)
PY
fi
QT_QPA_PLATFORM=xcb xvfb-run -a -s "-screen 0 1600x1000x24" "$build_dir/bin/pickline" --connect "$spec" \
  --bench-dashboard "$seconds" --time-scale "$k" ${PICKLINE_DASHBOARD_SHOTS:+--dashboard-shots "$PICKLINE_DASHBOARD_SHOTS"}
