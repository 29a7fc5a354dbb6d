#!/bin/sh
# ctest's ParaView test: the bundled default run with snapshots, then ParaView checks them
# against summary.json and breaks.csv and draws the crack network (tools/paraview/crack_network.py).
# Usage: crack_network_test.sh THERMODEM PVBATCH XVFB_RUN SCRIPT OUTDIR
set -eu
thermodem=$1 pvbatch=$2 xvfb_run=$3 script=$4 out=$5
rm -rf "$out"
"$thermodem" run --set output.snapshots_every_iterations=2000 --out "$out/default" --threads 1
# Debian's ParaView renders through X (GLX); Xvfb gives it a display. Once in a fresh CI run
# pvbatch found no X server on the display xvfb-run had just chosen ("bad X server connection.
# DISPLAY=:99. Aborting." after the checks had passed): that, and only that, is tried again,
# on a new server, at most twice more.
log="$out/pvbatch.log"
for attempt in 1 2 3; do
  if "$xvfb_run" -a -s "-screen 0 1280x1024x24 +extension GLX" \
      "$pvbatch" "$script" "$out/default" --check --png "$out/crack_network.png" >"$log" 2>&1; then
    cat "$log"
    break
  fi
  cat "$log"
  grep -q "bad X server connection" "$log" || exit 1
  [ "$attempt" -lt 3 ] || exit 1
  echo "crack_network_test: no X server for pvbatch (attempt $attempt), trying again" >&2
  sleep 2
done
test -s "$out/crack_network.png"
