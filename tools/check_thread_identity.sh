#!/usr/bin/env bash
# Runs a scenario on 1 and on 2 threads and checks that both give the same bits: the final
# checkpoints (h5diff, excluding /meta and /engine/threads, which legitimately differ:
# checkpoints/FORMAT.md), summary.json, timeseries.csv, breaks.csv and history.csv (cmp).
#
# Usage: tools/check_thread_identity.sh SCENARIO [OUTDIR] [-- EXTRA RUN ARGUMENTS...]
#   SCENARIO  a scenario, e.g. scenarios/benchmarks/damaged_vf45_100k.yaml
#   OUTDIR    where the two runs go, as OUTDIR/threads1 and OUTDIR/threads2
#             (default: out/thread_identity/<scenario file name>); both are replaced
#   after --  passed to both `thermodem run`s, e.g. -- --set sample.build.elements=10000
# Environment: THERMODEM, the driver (default: build/bin/thermodem of this checkout).
# Prints each run's iterations, broken bonds and wall time, then "identical" or the first
# difference. Exit 0 identical, 1 a difference or a failed run, 2 bad usage or missing tools.
set -euo pipefail

usage() {
  awk 'NR > 1 && /^#/ { sub(/^# ?/, ""); print; next } NR > 1 { exit }' "$0" >&2
  exit 2
}
die() {
  echo "check_thread_identity: $*" >&2
  exit 2
}

[ $# -ge 1 ] || usage
case "$1" in -h | --help) usage ;; esac
scenario=$1
shift
outdir=""
if [ $# -ge 1 ] && [ "$1" != "--" ]; then
  outdir=$1
  shift
fi
extra=()
if [ $# -ge 1 ]; then
  [ "$1" = "--" ] || die "unexpected argument '$1' (extra run arguments go after --)"
  shift
  extra=("$@")
fi

root=$(cd "$(dirname "$0")/.." && pwd)
thermodem=${THERMODEM:-$root/build/bin/thermodem}
[ -f "$scenario" ] || die "no scenario file '$scenario'"
[ -x "$thermodem" ] || die "no driver at '$thermodem' (build first, or set THERMODEM)"
command -v h5diff >/dev/null || die "h5diff not found (Debian package hdf5-tools)"
command -v python3 >/dev/null || die "python3 not found (Debian package python3)"
[ -n "$outdir" ] || outdir=out/thread_identity/$(basename "${scenario%.*}")

# run THREADS: `thermodem run` on exactly THREADS threads (--exact-threads) into $outdir/threadsTHREADS, log in run.log; sets wall_T.
run() {
  local t=$1 dir=$outdir/threads$1
  rm -rf "$dir"
  mkdir -p "$dir"
  local t0=$EPOCHREALTIME
  if ! nice "$thermodem" run "$scenario" --out "$dir" --threads "$t" --exact-threads "${extra[@]}" >"$dir/run.log" 2>&1; then
    echo "check_thread_identity: the run on $t thread(s) failed; the end of $dir/run.log:" >&2
    tail -n 20 "$dir/run.log" >&2
    exit 1
  fi
  printf -v "wall_$t" '%s' "$(awk -v a="$t0" -v b="$EPOCHREALTIME" 'BEGIN { printf "%.1f", b - a }')"
}

report() {
  local t=$1 dir=$outdir/threads$1 wall_var=wall_$1
  local s=$dir/summary.json
  [ -f "$s" ] || { echo "check_thread_identity: no $s" >&2; exit 1; }
  python3 - "$s" "$t" "${!wall_var}" "$dir/timings.json" <<'PY'
import json, sys
s = json.load(open(sys.argv[1]))
w = json.load(open(sys.argv[4]))
print(f"{sys.argv[2]} thread(s): {s['elements']} elements, {s['bonds']} bonds, {s['broken_bonds']} broken, "
      f"{s['iterations']} iterations, wall {sys.argv[3]} s (timings.json wall_s {w['wall_s']:.1f} s, packing included)")
PY
}

echo "scenario $scenario, runs in $outdir"
run 1
report 1
run 2
report 2

a=$outdir/threads1
b=$outdir/threads2
for f in checkpoints/final.h5 timeseries.csv breaks.csv; do
  [ -f "$a/$f" ] && [ -f "$b/$f" ] || { echo "check_thread_identity: missing $f in $a or $b" >&2; exit 1; }
done

status=0
# h5diff: 0 equal, 1 different, 2 error. It lists zero-length datasets as "not comparable"
# without counting them as differences.
if h5out=$(h5diff --exclude-path /meta --exclude-path /engine/threads "$a/checkpoints/final.h5" \
  "$b/checkpoints/final.h5" 2>&1); then
  echo "checkpoints/final.h5: identical (h5diff, /meta and /engine/threads excluded)"
else
  echo "checkpoints/final.h5: DIFFERENT; h5diff's first lines:"
  printf '%s\n' "$h5out" | grep -v 'not comparable' | head -n 20
  status=1
fi
files=(summary.json timeseries.csv breaks.csv)
[ -f "$a/history.csv" ] && files+=(history.csv)
for f in "${files[@]}"; do
  if out=$(cmp "$a/$f" "$b/$f" 2>&1); then
    echo "$f: identical ($(wc -l <"$a/$f") lines)"
  else
    echo "$f: DIFFERENT: $out"
    line=$(printf '%s\n' "$out" | sed -n 's/.* differ: .*line \([0-9]*\).*/\1/p')
    if [ -n "$line" ]; then  # (not on "EOF on FILE": that file is a prefix of the other)
      echo "  1 thread:  $(sed -n "${line}p" "$a/$f")"
      echo "  2 threads: $(sed -n "${line}p" "$b/$f")"
    fi
    status=1
  fi
done
if [ $status -eq 0 ]; then echo "identical"; else echo "NOT identical"; fi
exit $status
