#!/usr/bin/env bash
# Runs every fuzz target of tests/fuzz (docs/reliability.md, "Fuzzing") for SECONDS each
# (default 30, the CI run), FUZZ_JOBS at a time (default 2), in the ASan + UBSan build build-asan/ (which
# tools/sanitize.sh shares), after writing the binary seeds and replaying the saved crash
# inputs; fails on any crash (its input is kept in build-asan/fuzz/artifacts/<target>/) or
# any sanitizer report. The corpus grows in build-asan/fuzz/corpus/<target>/ across runs.
# Usage: tools/fuzz.sh [SECONDS]
set -euo pipefail
cd "$(dirname "$0")/.."
. tools/sanitizers/common.sh
seconds=${1:-30}
tools/install-deps.sh
start=$(date +%s)
sanitizer_build build-asan address,undefined -DTHERMODEM_FUZZ=ON -DTHERMODEM_FUZZ_SECONDS="$seconds"
rm -rf build-asan/sanitizer-reports/*
ctest --test-dir build-asan -L fuzz -j "${FUZZ_JOBS:-2}" --output-on-failure
check_reports build-asan
# Each target's last statistics: executions, coverage (cov: edges, ft: features), corpus.
for log in build-asan/fuzz/logs/*.log; do
  [ -f "$log" ] || continue
  printf '%-22s %s\n' "$(basename "$log" .log)" "$(grep -E '^#[0-9]+.*(DONE|cov:)' "$log" | tail -1)"
done
echo "fuzz: passed in $(( $(date +%s) - start )) s ($seconds s per target)"
