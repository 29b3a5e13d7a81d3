#!/usr/bin/env bash
# Installs, from Debian 12's packages, exactly what ealio's build, tests and demo need.
# Idempotent: does nothing when everything is already installed.
#   scripts/install_deps.sh         the build, tests and demo
#   scripts/install_deps.sh --fuzz  also clang with libFuzzer and the symbolizer (scripts/fuzz.sh)
set -euo pipefail

PACKAGES=(
  build-essential cmake pkg-config
  libeigen3-dev libceres-dev libsuitesparse-dev libgoogle-glog-dev libgflags-dev
  libpcl-dev libyaml-cpp-dev libtbb-dev libboost-filesystem-dev libbz2-dev
  libsqlite3-dev libzstd-dev liblz4-dev zlib1g-dev
  librosbag-storage-dev libroslz4-dev libsensor-msgs-dev libnav-msgs-dev libgeometry-msgs-dev
  libtf2-msgs-dev
  libgtest-dev libgmock-dev libbenchmark-dev
  python3-rosbag python3-matplotlib python3-numpy python3-yaml
  # The live node (ros/) and its test: roscpp, a master, and rospy to play and record.
  libroscpp-dev libtopic-tools-dev libtf2-msgs-dev libdiagnostic-msgs-dev
  python3-rosmaster python3-rospy python3-roslaunch python3-nav-msgs python3-tf2-msgs
  python3-diagnostic-msgs
)
# libclang_rt.fuzzer is in libclang-rt-14-dev, which clang only recommends.
FUZZ_PACKAGES=(clang libclang-rt-14-dev llvm-14)
case "${1:-}" in
  "") ;;
  --fuzz) PACKAGES+=("${FUZZ_PACKAGES[@]}") ;;
  *) echo "usage: $0 [--fuzz]" >&2; exit 2 ;;
esac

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
