#!/usr/bin/env bash
# Installs every build and test dependency of forcelab from Debian packages, by name.
# Nothing is downloaded any other way. Safe to run again.
set -euo pipefail
PACKAGES=(
  build-essential cmake ninja-build pkg-config git clang-format
  clang libclang-rt-14-dev
  libeigen3-dev libbullet-dev libbullet-extras-dev
  libsdl2-dev libimgui-dev libosmesa6-dev libstb-dev libx11-dev
  liburdfdom-dev libyaml-cpp-dev nlohmann-json3-dev
  libgtest-dev libgmock-dev libbenchmark-dev liborocos-kdl-dev libmujoco-dev
  xvfb xauth libgl1-mesa-dri libglx-mesa0 python3-junitparser xdotool x11-utils
  python3-dev pybind11-dev python3-numpy python3-pytest python3-pandas python3-matplotlib mypy
  munge slurmctld slurmd slurm-client
)
missing=()
for p in "${PACKAGES[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
if [ ${#missing[@]} -gt 0 ]; then
  SUDO=""
  [ "$(id -u)" -ne 0 ] && SUDO="sudo"
  $SUDO apt-get update -q
  DEBIAN_FRONTEND=noninteractive $SUDO apt-get install -y -q "${missing[@]}"
fi
