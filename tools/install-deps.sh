#!/usr/bin/env bash
# Installs the Debian 12 packages thermodem needs to build, test and plot, when missing.
# Usage: tools/install-deps.sh   (as root, or with sudo available)
set -euo pipefail
packages=(
  cmake g++ make pkg-config
  libeigen3-dev libcgal-dev libgmp-dev libmpfr-dev
  libhdf5-dev hdf5-tools
  libboost-dev libboost-serialization-dev
  catch2 libyaml-cpp-dev libcli11-dev nlohmann-json3-dev
  libzip-dev zip unzip libpugixml-dev
  libopenmpi-dev openmpi-bin
  python3-matplotlib python3-h5py python3-numpy
)
missing=()
for p in "${packages[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
if [ ${#missing[@]} -eq 0 ]; then
  echo "install-deps: all ${#packages[@]} packages present"
  exit 0
fi
echo "install-deps: installing ${missing[*]}"
SUDO=""
[ "$(id -u)" -eq 0 ] || SUDO="sudo"
$SUDO apt-get update -q
DEBIAN_FRONTEND=noninteractive $SUDO apt-get install -y -q --no-install-recommends "${missing[@]}"
