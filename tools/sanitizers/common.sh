# Shared by tools/sanitize.sh and tools/fuzz.sh (sourced): configures and builds one sanitizer
# build with Debian's clang 14, and checks a build's sanitizer-reports/ folder.

# sanitizer_build DIR SANITIZERS [CMAKE ARGS...] [-- TARGETS...]
sanitizer_build() {
  local dir=$1 sanitize=$2
  shift 2
  local args=() targets=()
  while [ $# -gt 0 ]; do
    if [ "$1" = "--" ]; then shift; targets=("$@"); break; fi
    args+=("$1"); shift
  done
  local launcher=()
  if command -v ccache >/dev/null; then
    launcher=(-DCMAKE_CXX_COMPILER_LAUNCHER=ccache -DCMAKE_C_COMPILER_LAUNCHER=ccache)
  fi
  cmake -S . -B "$dir" -DCMAKE_BUILD_TYPE=Debug -DCMAKE_C_COMPILER="${SANITIZER_CC:-clang-14}" \
    -DCMAKE_CXX_COMPILER="${SANITIZER_CXX:-clang++-14}" -DTHERMODEM_SANITIZE="$sanitize" \
    -DCGAL_DO_NOT_WARN_ABOUT_CMAKE_BUILD_TYPE=TRUE "${launcher[@]}" "${args[@]}" >/dev/null
  local target_args=()
  for t in "${targets[@]}"; do target_args+=(--target "$t"); done
  cmake --build "$dir" -j "$(nproc)" "${target_args[@]}"
}

# check_reports DIR: prints every sanitizer report under DIR/sanitizer-reports; fails if any.
check_reports() {
  local reports=$1/sanitizer-reports
  local n
  n=$(find "$reports" -type f 2>/dev/null | wc -l)
  if [ "$n" -ne 0 ]; then
    echo "sanitizer reports in $reports ($n):" >&2
    for f in "$reports"/*; do echo "=== $f" >&2; cat "$f" >&2; done
    return 1
  fi
  echo "sanitizer reports in $reports: none"
}
