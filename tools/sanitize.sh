#!/usr/bin/env bash
# The sanitizer runs of the test suite (docs/reliability.md, "Sanitizers"), with Debian's clang 14:
#   asan     build-asan/ (-fsanitize=address,undefined -fno-sanitize-recover=undefined, -O1 -g,
#            and the fuzz targets, which tools/fuzz.sh runs): the whole ctest suite but the fuzz label
#   tsan     build-tsan/ (-fsanitize=thread, OpenMP through libomp + Archer, no Python module): the
#            threaded tests (tests/CMakeLists.txt), on two threads
#   ci-asan  what .ci/run runs in its time: build-asan/ without the Python module, the fuzz
#            targets' short runs (30 s each, two at a time) and their saved crashes, then the
#            suite's tests but the long ones (CI_SKIP below)
#   ci-tsan  build-tsan/'s tests binary only (no CLI: its threaded tests run the engine, the
#            bond pass and the builder in the test process), those threaded tests
# Each fails when a test fails or when any sanitizer report was written (even by a process
# whose test passed). Usage: tools/sanitize.sh [asan|tsan|ci-asan|ci-tsan]...  (default: asan tsan)
set -euo pipefail
cd "$(dirname "$0")/.."
. tools/sanitizers/common.sh
tools/install-deps.sh
# The CI runs leave out the suite's long tests (over 5 s each in the Release build, so minutes
# under the sanitizers); tools/sanitize.sh asan and tsan run them.
CI_SKIP='^(paraview|python)\.|bench --json|selsing|killed|resume|two threads|bundled default|free_expansion|periodic packing|undamaged_vf30|coarse and fine master steps|bit-identical with 1 and 2 threads|tensile_glass|sweep'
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
    ci-asan)
      sanitizer_build build-asan address,undefined -DTHERMODEM_FUZZ=ON -DTHERMODEM_PYTHON=OFF -DTHERMODEM_FUZZ_SECONDS=30 \
        -- thermodem fmu thermodem_tests fuzz_targets
      rm -rf build-asan/sanitizer-reports/*
      ctest --test-dir build-asan -L fuzz -j 2 --output-on-failure
      ctest --test-dir build-asan -LE fuzz -E "$CI_SKIP" -j 2 --output-on-failure
      check_reports build-asan ;;
    ci-tsan)
      sanitizer_build build-tsan thread -DTHERMODEM_PYTHON=OFF -- thermodem_tests
      rm -rf build-tsan/sanitizer-reports/*
      ctest --test-dir build-tsan -E 'check_thread_identity|bench --json|resume|a run on two threads' -j 2 --output-on-failure
      check_reports build-tsan ;;
    *) echo "usage: tools/sanitize.sh [asan|tsan|ci-asan|ci-tsan]..." >&2; exit 2 ;;
  esac
  echo "sanitize $kind: passed in $(( $(date +%s) - start )) s"
done
