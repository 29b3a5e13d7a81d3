#!/usr/bin/env bash
# Installs, from Debian 12's packages, exactly what ealio's build, tests and demo need.
# Idempotent: does nothing when everything is already installed.
set -euo pipefail

PACKAGES=(
  build-essential cmake pkg-config
  libeigen3-dev libceres-dev libsuitesparse-dev libgoogle-glog-dev libgflags-dev
  libpcl-dev libyaml-cpp-dev libtbb-dev libboost-filesystem-dev libbz2-dev
  librosbag-storage-dev libroslz4-dev libsensor-msgs-dev libnav-msgs-dev libgeometry-msgs-dev
  libgtest-dev libgmock-dev libbenchmark-dev
  python3-rosbag python3-matplotlib python3-numpy python3-yaml
)

missing=()
for pkg in "${PACKAGES[@]}"; do
  dpkg-query -W -f='${Status}' "$pkg" 2>/dev/null | grep -q "install ok installed" || missing+=("$pkg")
done
if [ ${#missing[@]} -eq 0 ]; then
  echo "install_deps: all ${#PACKAGES[@]} packages present"
  exit 0
fi
echo "install_deps: installing ${missing[*]}"
SUDO=""
[ "$(id -u)" -eq 0 ] || SUDO="sudo"
$SUDO apt-get update -qq
DEBIAN_FRONTEND=noninteractive $SUDO apt-get install -y -qq --no-install-recommends "${missing[@]}"
