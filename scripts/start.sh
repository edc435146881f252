#!/usr/bin/env bash
# README command (1): install what is missing, build, and start the GUI on the built-in default cell.
# Without a display (no DISPLAY / WAYLAND_DISPLAY) the GUI runs under Xvfb, captures every view
# into build/screenshots/ and exits, so the command also works on a headless machine.
set -euo pipefail
root=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
bash "$root/scripts/install-deps.sh"
bash "$root/scripts/build.sh" --target pickline pickline_cli
build_dir=${PICKLINE_BUILD_DIR:-$root/build}
if [[ -n "${DISPLAY:-}" || -n "${WAYLAND_DISPLAY:-}" ]]; then
  exec env QT_QPA_PLATFORM="${QT_QPA_PLATFORM:-xcb}" "$build_dir/bin/pickline" "$@"
fi
echo "start: no display found; running the GUI under Xvfb and saving its views to $build_dir/screenshots"
exec xvfb-run -a -s "-screen 0 1600x1000x24" env QT_QPA_PLATFORM=xcb \
  "$build_dir/bin/pickline" --screenshot "$build_dir/screenshots" "$@"
