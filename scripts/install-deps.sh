#!/usr/bin/env bash
# The one list of Debian 12 packages Pickline needs. Idempotent: when everything is present it
# only runs dpkg-query and exits (well under a second). Run as root, or with sudo available.
set -euo pipefail

PACKAGES=(
  # toolchain
  build-essential cmake ninja-build pkg-config git
  # core: geometry, JSON, formatting, bracketed root finding
  libeigen3-dev nlohmann-json3-dev libfmt-dev libboost-dev
  # app: command-line parsing
  libcli11-dev
  # tests and benchmarks
  libgtest-dev libgmock-dev libbenchmark-dev
  # GUI: Qt 6 widgets, charts, SVG export, OpenGL widget (VTK host), Concurrent
  qt6-base-dev qt6-base-dev-tools qt6-charts-dev qt6-svg-dev libqt6opengl6-dev
  libgl1-mesa-dev libgl1-mesa-dri
  # live links: Modbus TCP (encoder), SQLite driver for Qt SQL (history); an independent Modbus
  # peer for the encoder-link tests (pymodbus' server imports pyserial and serial-asyncio)
  qt6-serialbus-dev libqt6sql6-sqlite python3-pymodbus python3-serial python3-serial-asyncio
  # 3D view and vision (GigE Vision cameras through Aravis)
  # (pkg-config aravis-0.8 needs libusb-1.0's .pc: a private requirement of Aravis)
  libvtk9-dev libopencv-dev libaravis-dev aravis-tools-cli libusb-1.0-0-dev
  # plant side: MQTT client library, and the broker the tests start on 127.0.0.1
  libmosquitto-dev mosquitto
  # codec fuzzing (libFuzzer ships with clang's runtime)
  clang libclang-rt-14-dev
  # headless GUI runs (tests, screenshots)
  xvfb xauth
  # running `sweep --shard K/N` / `optimize --shard K/N` on local cores (README, docs/sharding.md)
  parallel
)
# Opt-in, never needed by the build, the tests or the CI: a one-node Slurm on this machine to run
# scripts/shards.sbatch (scripts/slurm-local/start.sh sets this and calls this script).
if [[ ${PICKLINE_WITH_SLURM:-0} == 1 ]]; then
  PACKAGES+=(slurm-wlm slurm-client munge)
fi

# One dpkg-query for the whole list; a package it does not know is simply absent from its answer.
declare -A installed=()
while read -r name state; do
  [[ "$state" == "install ok installed" ]] && installed[${name%%:*}]=1
done < <(dpkg-query -W -f='${Package} ${Status}\n' "${PACKAGES[@]}" 2>/dev/null || true)
missing=()
for p in "${PACKAGES[@]}"; do
  [[ -n "${installed[$p]:-}" ]] || missing+=("$p")
done

if [[ ${#missing[@]} -eq 0 ]]; then
  exit 0
fi

echo "install-deps: installing ${#missing[@]} package(s): ${missing[*]}"
SUDO=""
if [[ $(id -u) -ne 0 ]]; then SUDO="sudo"; fi
export DEBIAN_FRONTEND=noninteractive
$SUDO apt-get update -qq
$SUDO apt-get install -y -qq --no-install-recommends "${missing[@]}"
