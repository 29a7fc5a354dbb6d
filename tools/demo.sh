#!/usr/bin/env bash
# Installs what is missing, builds the driver, and runs the bundled default scenario into
# out/default.
# Without --out, the run goes to out/<name> and replaces a previous demo's results there
# (--force); with --out, the folder must not hold another run's files (thermodem run's rule).
set -euo pipefail
cd "$(dirname "$0")/.."
tools/install-deps.sh
tools/build.sh thermodem  # the driver alone; tools/test.sh builds the rest
force=(--force)
for a in "$@"; do case "$a" in --out | --out=*) force=() ;; esac; done
build/bin/thermodem run "${force[@]}" "$@"
