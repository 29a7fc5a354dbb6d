#!/bin/sh
# ctest's ParaView test: the bundled default run with snapshots, then ParaView checks them
# against summary.json and breaks.csv and draws the crack network (tools/paraview/crack_network.py).
# Usage: crack_network_test.sh THERMODEM PVBATCH XVFB_RUN SCRIPT OUTDIR
set -eu
thermodem=$1 pvbatch=$2 xvfb_run=$3 script=$4 out=$5
rm -rf "$out"
"$thermodem" run --set output.snapshots_every_iterations=2000 --out "$out/default" --threads 1
# Debian's ParaView renders through X (GLX); Xvfb gives it a display.
"$xvfb_run" -a -s "-screen 0 1280x1024x24 +extension GLX" \
  "$pvbatch" "$script" "$out/default" --check --png "$out/crack_network.png"
test -s "$out/crack_network.png"
