#!/usr/bin/env bash
# Install the Debian bookworm packages quadsim needs. Idempotent; run as root (or with sudo).
set -euo pipefail
PKGS=(
  build-essential cmake pkg-config git
  libmujoco-dev libqhull-dev libeigen3-dev libosmesa6-dev
  libgtest-dev libgmock-dev libbenchmark-dev
  libavcodec-dev libavformat-dev libavutil-dev libswscale-dev ffmpeg
  libyaml-cpp-dev nlohmann-json3-dev libcli11-dev gnuplot-nox
  clang libclang-rt-14-dev ccache valgrind
  pybind11-dev python3-dev python3-numpy python3-pytest
)
missing=()
for p in "${PKGS[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
if [ ${#missing[@]} -eq 0 ]; then
  exit 0
fi
echo "quadsim setup: installing ${missing[*]}"
SUDO=""
if [ "$(id -u)" -ne 0 ]; then SUDO=sudo; fi
export DEBIAN_FRONTEND=noninteractive
$SUDO apt-get update -qq
$SUDO apt-get install -y -qq --no-install-recommends "${missing[@]}"
