#!/usr/bin/env bash
# The sanitizer runs of the test suite (docs/reliability.md, "Sanitizers"), with Debian's clang 14:
#   asan  build-asan/ (-fsanitize=address,undefined -fno-sanitize-recover=undefined, -O1 -g,
#         and the fuzz targets, which tools/fuzz.sh runs): the whole ctest suite but the fuzz label
#   tsan  build-tsan/ (-fsanitize=thread, OpenMP through libomp + Archer, no Python module): the
#         threaded tests (tests/CMakeLists.txt), on two threads
# Each fails when a test fails or when any sanitizer report was written (even by a process
# whose test passed). Usage: tools/sanitize.sh [asan|tsan]...  (default: both)
set -euo pipefail
cd "$(dirname "$0")/.."
. tools/sanitizers/common.sh
tools/install-deps.sh
kinds=("$@")
[ ${#kinds[@]} -gt 0 ] || kinds=(asan tsan)
for kind in "${kinds[@]}"; do
  start=$(date +%s)
  case $kind in
    asan)
      sanitizer_build build-asan address,undefined -DTHERMODEM_FUZZ=ON
      rm -rf build-asan/sanitizer-reports/*
      ctest --test-dir build-asan -LE fuzz -j 2 --output-on-failure
      check_reports build-asan ;;
    tsan)
      sanitizer_build build-tsan thread -DTHERMODEM_PYTHON=OFF
      rm -rf build-tsan/sanitizer-reports/*
      ctest --test-dir build-tsan -j 2 --output-on-failure
      check_reports build-tsan ;;
    *) echo "usage: tools/sanitize.sh [asan|tsan]..." >&2; exit 2 ;;
  esac
  echo "sanitize $kind: passed in $(( $(date +%s) - start )) s"
done
