#!/usr/bin/env bash
# Configures and builds thermodem into build/ (Release). Usage: tools/build.sh
set -euo pipefail
cd "$(dirname "$0")/.."
cmake -S . -B build -DCMAKE_BUILD_TYPE=Release
cmake --build build -j "$(nproc)"
