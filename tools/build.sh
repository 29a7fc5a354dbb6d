#!/usr/bin/env bash
# Configures and builds thermodem into build/ (Release): every target, or the ones named.
# Usage: tools/build.sh [TARGET...]   e.g. tools/build.sh thermodem   (the driver alone)
set -euo pipefail
cd "$(dirname "$0")/.."
cmake -S . -B build -DCMAKE_BUILD_TYPE=Release
targets=()
for t in "$@"; do targets+=(--target "$t"); done
cmake --build build -j "$(nproc)" "${targets[@]}"
