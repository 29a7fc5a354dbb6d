#!/bin/sh
# ctest's ParaView test: the bundled default run with snapshots, then ParaView checks them
# against summary.json and breaks.csv and draws the crack network (tools/paraview/crack_network.py).
# Usage: crack_network_test.sh THERMODEM PVBATCH XVFB_RUN SCRIPT OUTDIR
set -eu
thermodem=$1 pvbatch=$2 xvfb_run=$3 script=$4 out=$5
rm -rf "$out"
"$thermodem" run --set output.snapshots_every_iterations=2000 --out "$out/default" --threads 1
# Debian's ParaView renders through X (GLX); an Xvfb gives it a display. The server is started
# here, not by xvfb-run (XVFB_RUN names the package's folder): xvfb-run picks a display by its
# lock files and adds an xauth cookie, and under load pvbatch can find no server it may open on
# that display ("bad X server connection. DISPLAY=:99"), again on each retry. Xvfb -displayfd
# picks a free display itself and writes its number only once it accepts clients; -ac (no access
# control, for a local server that lives for this test) needs no cookie; its log is kept for a
# failure.
xvfb=$(dirname "$xvfb_run")/Xvfb
[ -x "$xvfb" ] || xvfb=$(command -v Xvfb) || { echo "crack_network_test: no Xvfb beside $xvfb_run" >&2; exit 1; }
display="$out/xvfb.display" xlog="$out/xvfb.log"
: >"$display"
"$xvfb" -displayfd 3 -screen 0 1280x1024x24 +extension GLX -nolisten tcp -ac 3>"$display" 2>"$xlog" &
xpid=$!
trap 'kill "$xpid" 2>/dev/null && wait "$xpid" 2>/dev/null; :' EXIT
waited=0
until [ -s "$display" ]; do
  kill -0 "$xpid" 2>/dev/null || { echo "crack_network_test: Xvfb exited:" >&2; cat "$xlog" >&2; exit 1; }
  [ "$waited" -lt 600 ] || { echo "crack_network_test: Xvfb not ready after 60 s:" >&2; cat "$xlog" >&2; exit 1; }
  sleep 0.1
  waited=$((waited + 1))
done
if ! DISPLAY=":$(head -n 1 "$display")" "$pvbatch" "$script" "$out/default" --check --png "$out/crack_network.png"; then
  echo "crack_network_test: pvbatch failed on DISPLAY=:$(head -n 1 "$display"); the Xvfb log:" >&2
  cat "$xlog" >&2
  exit 1
fi
test -s "$out/crack_network.png"
