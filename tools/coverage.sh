#!/usr/bin/env bash
# Line and branch coverage of the test suite, measured by gcovr (Debian's gcovr) over ctest:
# builds build-coverage/ (g++ --coverage -O1, no Python module), runs ctest there (all of it, or
# the tests matching CTEST_REGEX), and prints the totals of the project's own sources and the
# figures of the files named in COVERAGE_FILES (default: the FMUs' exported functions and the
# calibration). Usage: tools/coverage.sh        (writes build-coverage/coverage.txt as well)
#        CTEST_REGEX='FMI' tools/coverage.sh    (only the FMI tests)
set -euo pipefail
cd "$(dirname "$0")/.."
tools/install-deps.sh
dir=build-coverage
launcher=()
if command -v ccache >/dev/null; then
  launcher=(-DCMAKE_CXX_COMPILER_LAUNCHER=ccache -DCMAKE_C_COMPILER_LAUNCHER=ccache)
fi
cmake -S . -B "$dir" -DCMAKE_BUILD_TYPE=Debug -DTHERMODEM_COVERAGE=ON -DTHERMODEM_PYTHON=OFF \
  -DCGAL_DO_NOT_WARN_ABOUT_CMAKE_BUILD_TYPE=TRUE "${launcher[@]}" >/dev/null
cmake --build "$dir" -j "$(nproc)"
find "$dir" -name '*.gcda' -delete
regex=()
[ -n "${CTEST_REGEX:-}" ] && regex=(-R "$CTEST_REGEX")
ctest --test-dir "$dir" -j "$(nproc)" "${regex[@]}" --output-on-failure || echo "coverage: some tests failed (figures below still count what ran)" >&2
# The project's sources only: not the build's generated files, the tests or the fuzz targets.
filters=(--filter 'libdem/' --filter 'checkpoints/' --filter 'fmi_wrapper/' --filter 'tools/')
files=${COVERAGE_FILES:-fmi_wrapper/fmu/fmi2_api.cpp fmi_wrapper/fmu/fmi3_api.cpp tools/driver/calibration.cpp tools/cli/calibrate_command.cpp}
gcovr -r . --object-directory "$dir" "${filters[@]}" --exclude-unreachable-branches --exclude-throw-branches \
  --print-summary -o "$dir/coverage.txt" | tail -n 3
echo "coverage by file ($dir/coverage.txt has every file):"
for f in $files; do
  grep -E "^$f " "$dir/coverage.txt" || echo "$f: not compiled or not run"
done
