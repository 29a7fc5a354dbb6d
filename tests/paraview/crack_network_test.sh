#!/bin/sh
# ctest's ParaView test: the bundled default run with snapshots, then ParaView checks them
# against summary.json and breaks.csv and draws the crack network (tools/paraview/crack_network.py).
# Usage: crack_network_test.sh THERMODEM PVBATCH XVFB_RUN SCRIPT OUTDIR
set -eu
thermodem=$1 pvbatch=$2 xvfb_run=$3 script=$4 out=$5
rm -rf "$out"
"$thermodem" run --set output.snapshots_every_iterations=2000 --out "$out/default" --threads 1
# Debian's ParaView renders through X (GLX); an Xvfb gives it a display, started here, not by
# xvfb-run (XVFB_RUN names the package's folder): -displayfd picks a free display and writes its
# number only once the server accepts clients, and -ac (no access control, for a local server
# that lives for this test) needs no xauth cookie. At the end of a fresh CI run's suite pvbatch
# can find no server it may open ("bad X server connection"), under xvfb-run too and on retries
# within 10 s, while the same test passes alone and under load: that failure, and only that, is
# tried again on a new server after 5 s and then 20 s, printing the X socket folder and the
# server's state.
xvfb=$(dirname "$xvfb_run")/Xvfb
[ -x "$xvfb" ] || xvfb=$(command -v Xvfb) || { echo "crack_network_test: no Xvfb beside $xvfb_run" >&2; exit 1; }
display="$out/xvfb.display" xlog="$out/xvfb.log" log="$out/pvbatch.log"
xpid=
# Stops the server, if one runs (wait gives its SIGTERM status, 143: not a failure here).
stop_xvfb() { [ -z "$xpid" ] || { kill "$xpid" 2>/dev/null || :; wait "$xpid" 2>/dev/null || :; }; xpid=; }
trap 'stop_xvfb; :' EXIT
start_xvfb() {
  : >"$display"
  "$xvfb" -displayfd 3 -screen 0 1280x1024x24 +extension GLX -nolisten tcp -ac 3>"$display" 2>"$xlog" &
  xpid=$!
  waited=0
  until [ -s "$display" ]; do
    kill -0 "$xpid" 2>/dev/null || { echo "crack_network_test: Xvfb exited:" >&2; cat "$xlog" >&2; exit 1; }
    [ "$waited" -lt 600 ] || { echo "crack_network_test: Xvfb not ready after 60 s:" >&2; cat "$xlog" >&2; exit 1; }
    sleep 0.1
    waited=$((waited + 1))
  done
}
for pause in 5 20 none; do
  start_xvfb
  n=$(head -n 1 "$display")
  if DISPLAY=":$n" "$pvbatch" "$script" "$out/default" --check --png "$out/crack_network.png" >"$log" 2>&1; then
    cat "$log"
    break
  fi
  cat "$log"
  echo "crack_network_test: pvbatch failed on DISPLAY=:$n (Xvfb $(kill -0 "$xpid" 2>/dev/null && echo running ||
    echo gone)); its log:" >&2
  cat "$xlog" >&2
  ls -la /tmp/.X11-unix >&2 || :
  grep -q "bad X server connection" "$log" && [ "$pause" != none ] || exit 1
  stop_xvfb
  echo "crack_network_test: no X server pvbatch could open, trying again on a new server in $pause s" >&2
  sleep "$pause"
done
test -s "$out/crack_network.png"
