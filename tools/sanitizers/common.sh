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
# One kind of file is not a finding: ASan's warning that an allocation of an impossible size
# failed, alone in its file. Under allocator_may_return_null=1 (the suite and the HDF5 fuzz
# targets, tools/sanitizers/sanitizer_env.cmake) that allocation returned NULL, as it does
# without ASan, and the reader refused the file: HDF5 asking for the size a damaged header
# announces (tests/fuzz/regressions/sample_file/hdf5-huge-header-size.h5).
check_reports() {
  local reports=$1/sanitizer-reports
  local findings=() refused=0 f
  for f in "$reports"/*; do
    [ -f "$f" ] || continue
    if ! grep -qv -E '^==[0-9]+==WARNING: AddressSanitizer failed to allocate 0x[0-9a-f]+ bytes$' "$f"; then
      refused=$((refused + 1))
    else
      findings+=("$f")
    fi
  done
  [ "$refused" -eq 0 ] || echo "sanitizer reports in $reports: $refused impossible allocations refused (NULL returned, not findings)"
  if [ ${#findings[@]} -ne 0 ]; then
    echo "sanitizer reports in $reports (${#findings[@]}):" >&2
    for f in "${findings[@]}"; do echo "=== $f" >&2; cat "$f" >&2; done
    return 1
  fi
  echo "sanitizer reports in $reports: no findings"
}
