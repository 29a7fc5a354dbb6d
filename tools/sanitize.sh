#!/usr/bin/env bash
# The sanitizer runs of the test suite (docs/reliability.md, "Sanitizers"), with Debian's clang 14:
#   asan     build-asan/ (-fsanitize=address,undefined -fno-sanitize-recover=undefined, -O1 -g,
#            and the fuzz targets, which tools/fuzz.sh runs): the whole ctest suite but the fuzz label
#   tsan     build-tsan/ (-fsanitize=thread, OpenMP through libomp + Archer, no Python module): the
#            threaded tests (tests/CMakeLists.txt), on two threads
#   ci-asan  what .ci/run runs in its time: build-asan-ci/, the engine half of the tests
#            (THERMODEM_TEST_SCOPE=engine: tests/unit, physics, checkpoint, stepper, in the test
#            process) but its three longest (CI_ASAN_SKIP), and the fuzz targets that need
#            neither the driver nor the FMU: the text readers' 30 s runs (scenario, overrides,
#            schedule CSV; their seeds are committed) and every target's saved crashes
#   ci-tsan  build-tsan-ci/: the threaded tests of the engine half
# Each fails when a test fails or when any sanitizer report was written (even by a process
# whose test passed). Usage: tools/sanitize.sh [asan|tsan|ci-asan|ci-tsan]...  (default: asan tsan)
set -euo pipefail
cd "$(dirname "$0")/.."
. tools/sanitizers/common.sh
tools/install-deps.sh
# The fuzz targets built for ci-asan: all but the FMU's two (which need the FMU, built by the
# driver); their ctest runs, without fuzz.seeds (the driver's seeds).
CI_FUZZ_TARGETS=(fuzz_scenario fuzz_overrides fuzz_schedule_csv fuzz_model_description fuzz_sample_file
                 fuzz_checkpoint_hdf5 fuzz_state_buffer)
# The engine tests ci-asan leaves to the whole run (tools/sanitize.sh asan): each packs large
# or many samples, 2-5 min under ASan (the periodic packing's size study, the every_step
# relaxation at two step sizes, the impossible inclusion specs).
CI_ASAN_SKIP='periodic packing: the bulk density|every_step relaxes each step|inclusions: impossible specs'
CI_FUZZ_TESTS='^fuzz\.(scenario|overrides|schedule_csv)$|^fuzz\.(scenario|overrides|schedule_csv|model_description|sample_file|checkpoint_hdf5|state_buffer)\.regressions$'
kinds=("$@")
[ ${#kinds[@]} -gt 0 ] || kinds=(asan tsan)
for kind in "${kinds[@]}"; do
  start=$(date +%s)
  case $kind in
    asan)
      sanitizer_build build-asan address,undefined -DTHERMODEM_FUZZ=ON -DTHERMODEM_PYTHON=ON -DTHERMODEM_TEST_SCOPE=all
      rm -rf build-asan/sanitizer-reports/*
      ctest --test-dir build-asan -LE fuzz -j 2 --output-on-failure
      check_reports build-asan ;;
    tsan)
      sanitizer_build build-tsan thread -DTHERMODEM_PYTHON=OFF -DTHERMODEM_TEST_SCOPE=all
      rm -rf build-tsan/sanitizer-reports/*
      ctest --test-dir build-tsan -j 2 --output-on-failure
      check_reports build-tsan ;;
    ci-asan)
      sanitizer_build build-asan-ci address,undefined -DTHERMODEM_FUZZ=ON -DTHERMODEM_PYTHON=OFF \
        -DTHERMODEM_FUZZ_SECONDS=30 -DTHERMODEM_TEST_SCOPE=engine -- thermodem_tests "${CI_FUZZ_TARGETS[@]}"
      rm -rf build-asan-ci/sanitizer-reports/*
      ctest --test-dir build-asan-ci -R "$CI_FUZZ_TESTS" -FS fuzz_seeds -j 2 --output-on-failure
      ctest --test-dir build-asan-ci -LE fuzz -E "$CI_ASAN_SKIP" -j 2 --output-on-failure
      check_reports build-asan-ci ;;
    ci-tsan)
      sanitizer_build build-tsan-ci thread -DTHERMODEM_PYTHON=OFF -DTHERMODEM_TEST_SCOPE=engine -- thermodem_tests
      rm -rf build-tsan-ci/sanitizer-reports/*
      ctest --test-dir build-tsan-ci -j 2 --output-on-failure
      check_reports build-tsan-ci ;;
    *) echo "usage: tools/sanitize.sh [asan|tsan|ci-asan|ci-tsan]..." >&2; exit 2 ;;
  esac
  echo "sanitize $kind: passed in $(( $(date +%s) - start )) s"
done
