#!/bin/sh
# Runs one fuzz target (ctest fuzz.<name>), its whole output into LOG; prints the last status
# lines (executions, cov: edges, ft: features, corpus) and the final statistics, and the end
# of the log when the target failed. Usage: run_fuzzer.sh LOG TARGET ARGS...
log=$1
shift
"$@" >"$log" 2>&1
rc=$?
grep -E '^#[0-9]+' "$log" | tail -2
grep -E '^stat::' "$log"
if [ $rc -ne 0 ]; then
  echo "--- $1 exited with $rc; the end of $log:"
  tail -60 "$log"
fi
exit $rc
