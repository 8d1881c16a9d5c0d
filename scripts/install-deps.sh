#!/usr/bin/env bash
# Installs every Debian package sonopath needs (build, tests, demo). Idempotent: re-running is a no-op.
set -euo pipefail

packages=(
  build-essential cmake ninja-build pkg-config clang-format git
  libeigen3-dev libpcl-dev libcgal-dev libopencv-dev
  libyaml-cpp-dev nlohmann-json3-dev
  libavformat-dev libavcodec-dev libavutil-dev
  libmujoco-dev libosmesa6-dev
  liborocos-kdl-dev liburdfdom-dev
  libplplot-dev plplot-driver-cairo
  libgtest-dev libgmock-dev libbenchmark-dev
  libopenmpi-dev openmpi-bin       # the campaign's ranks (mpirun -n K sonopath campaign)
  clang libclang-rt-14-dev valgrind  # fuzzing (libFuzzer), the memcheck step
  pybind11-dev python3-dev python3-numpy python3-pytest  # the Python bindings and their tests
  libcli11-dev                     # the command line (apps/sonopath)
  cyclonedds-dev cyclonedds-tools  # the two-machine link over DDS (dds/), its C API and idlc
  libddsc0debian openssl libssl-dev  # DDS Security's plugins; scripts/make-keystore.sh; the keystore's checks
  nftables iproute2                # the link tests: network namespaces with packet loss
)

missing=()
for p in "${packages[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
if [ ${#missing[@]} -eq 0 ]; then
  echo "install-deps: all ${#packages[@]} packages present"
  exit 0
fi

SUDO=""
[ "$(id -u)" -eq 0 ] || SUDO="sudo"
export DEBIAN_FRONTEND=noninteractive
$SUDO apt-get update -q
$SUDO apt-get install -y -q --no-install-recommends "${missing[@]}"
