#!/usr/bin/env bash
# Installs what is missing, builds, and runs the bundled default scenario into out/default.
set -euo pipefail
cd "$(dirname "$0")/.."
tools/install-deps.sh
tools/build.sh
build/bin/thermodem run "$@"
