#!/bin/sh
# One and two engine threads on an idle machine and with one core kept busy:
#   tools/bench_threads_under_load.sh [THERMODEM_BINARY ...]
# For each binary (default build/bin/thermodem; give an older build's too to compare), runs
# `thermodem bench` on 2,000 and 10,000 elements with 1 and 2 threads, first as the machine is,
# then with a busy loop pinned on the last CPU (the "other core busy" of a shared machine),
# alternating the binaries so that a drift of the machine's speed hits them alike. Prints the
# load average before each block and the bench's iterations/s lines. Read the loaded figures
# against the idle ones of the same binary; on a shared machine, say the load average.
set -eu
[ $# -gt 0 ] || set -- build/bin/thermodem
samples=${THERMODEM_BENCH_SAMPLES:-/tmp/thermodem-bench-samples}
mkdir -p "$samples"
last_cpu=$(($(nproc) - 1))
busy=""
stop_busy() { [ -n "$busy" ] && kill "$busy" 2>/dev/null; busy=""; }
trap stop_busy EXIT INT TERM
for state in idle loaded; do
  if [ "$state" = loaded ]; then
    taskset -c "$last_cpu" sh -c 'while :; do :; done' &
    busy=$!
    sleep 1
  fi
  for bin in "$@"; do
    echo "== $state: $bin; $(uptime | sed 's/.*load/load/')"
    env -u OMP_WAIT_POLICY -u GOMP_SPINCOUNT "$bin" bench --elements 2000 10000 --threads 1 2 --iterations 300 --repeats 3 \
      --no-checkpoint --samples "$samples" | grep -E '^elements|threads [12], (breaking|frozen)|bit-identical'
  done
  stop_busy
done
