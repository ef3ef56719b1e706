#!/usr/bin/env bash
# Installs the Debian 12 packages this project needs, and only those; skips what is
# present, so running it again is a no-op. No download from anywhere but apt.
#   scripts/setup.sh   build, test and experiment dependencies, with the PyTorch twin's
#                      (python/: its tests are in the suite, it is the speed peer of benchmarks/)
set -euo pipefail

packages=(
  build-essential cmake pkg-config
  libceres-dev libeigen3-dev libgflags-dev libgoogle-glog-dev
  libopencv-dev libopencv-contrib-dev
  libgtest-dev googletest libbenchmark-dev
  nlohmann-json3-dev
  libopenmpi-dev openmpi-bin
  python3 python3-torch python3-numpy python3-opencv python3-onnx python3-pytest
)

missing=()
for p in "${packages[@]}"; do
  if ! dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed"; then
    missing+=("$p")
  fi
done

if [[ ${#missing[@]} -eq 0 ]]; then
  echo "setup: all ${#packages[@]} packages present"
  exit 0
fi

sudo=""
if [[ $(id -u) -ne 0 ]]; then
  command -v sudo >/dev/null || { echo "setup: need root or sudo to install: ${missing[*]}" >&2; exit 1; }
  sudo="sudo"
fi
echo "setup: installing ${missing[*]}"
export DEBIAN_FRONTEND=noninteractive
$sudo apt-get update -qq
$sudo apt-get install -y -qq --no-install-recommends "${missing[@]}"
