#!/usr/bin/env bash
# Installs the Debian 12 packages thermodem needs to build, test and plot, when missing.
# pybind11-dev, python3-dev: the Python module; python3-pip, python3-setuptools, python3-wheel,
# python3-venv: `pip install --no-build-isolation .` into a venv (docs/python.md); paraview (pvbatch), python3-paraview, xvfb,
# xauth, libgl1-mesa-dri: the ParaView test (without Mesa's DRI drivers pvbatch aborts on the
# X connection). ParaView is the big one: on a Debian 12 VM with the rest installed, 168
# packages, 154 MB of archives (84 MB of them not yet cached), 834 MB on disk, 2 min 51 s to
# install on a loaded machine. clang-14, libclang-rt-14-dev (the sanitizer and
# libFuzzer runtimes) and libomp-14-dev (LLVM's OpenMP, and Archer for ThreadSanitizer): the
# sanitizer and fuzz builds (tools/sanitize.sh, tools/fuzz.sh). gcovr: tools/coverage.sh.
# g++-aarch64-linux-gnu: the test that the engine compiles off x86-64 (tests/portable).
# libsuitesparse-dev: CHOLMOD, the static solver's factorisation (libdem/static).
# Usage: tools/install-deps.sh   (as root, or with sudo available)
set -euo pipefail
packages=(
  cmake g++ make pkg-config
  libeigen3-dev libcgal-dev libgmp-dev libmpfr-dev
  libsuitesparse-dev
  libhdf5-dev hdf5-tools
  libboost-dev libboost-serialization-dev
  catch2 libyaml-cpp-dev libcli11-dev nlohmann-json3-dev
  libzip-dev zip unzip libpugixml-dev
  libopenmpi-dev openmpi-bin
  python3-matplotlib python3-h5py python3-numpy
  pybind11-dev python3-dev python3-pip python3-setuptools python3-wheel python3-venv
  paraview python3-paraview xvfb xauth libgl1-mesa-dri
  clang-14 libclang-rt-14-dev libomp-14-dev
  gcovr
  g++-aarch64-linux-gnu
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
