#!/usr/bin/env bash
# Copies the record of a `thermodem sweep` folder into RECORD, small enough to keep under
# version control (docs/paper/data/): its tables (results.csv, table.csv, timings.csv,
# failures.csv), its sweep file and material inputs (without their .origin files, which hold
# this machine's paths), and for every finished run the three files by which a sweep knows it
# finished (scenario.yaml, summary.json, sweep_run.json); with --timeseries also each run's
# timeseries.csv (the figures drawn against the iterations or the temperature need them), with
# --timeseries=PATTERN only those of the runs whose id matches the shell pattern (Figure 16
# draws the damaged 45 % runs only: '*=base_volume_fraction=0.45_*'). Checkpoints, break logs
# (megabytes for a damaged run), HDF5 copies and logs are left out.
# A record is itself a sweep folder: copied to a machine and given to the same sweep command
# as --out, it keeps every recorded run (its summary is checked against its scenario's hash)
# and runs the others, so a study continues where any machine left it:
#   cp -r docs/paper/data/res100k out/paper/res100k
#   build/bin/thermodem sweep scenarios/paper/resolution_100k.yaml --out out/paper/res100k --jobs 2
# Usage: tools/study_record.sh SWEEP_DIR RECORD [--timeseries[=PATTERN]]   (RECORD is replaced)
set -euo pipefail
usage() { echo "usage: $0 SWEEP_DIR RECORD [--timeseries[=PATTERN]]" >&2; exit 2; }
[ $# -ge 2 ] && [ $# -le 3 ] || usage
src=$1 dst=$2 timeseries=""  # the pattern of the runs whose timeseries.csv is kept
if [ $# -eq 3 ]; then
  case $3 in
    --timeseries) timeseries="*" ;;
    --timeseries=?*) timeseries=${3#--timeseries=} ;;
    *) usage ;;
  esac
fi
for f in sweep.yaml results.csv table.csv; do
  [ -f "$src/$f" ] || { echo "$0: $src: no $f (not the --out folder of a thermodem sweep)" >&2; exit 2; }
done
[ "$(cd "$src" && pwd -P)" != "$(mkdir -p "$dst" && cd "$dst" && pwd -P)" ] ||
  { echo "$0: RECORD must not be SWEEP_DIR" >&2; exit 2; }
tmp=$(mktemp -d "$(dirname "$dst")/.record.XXXXXX")
trap 'rm -rf "$tmp"' EXIT
for f in sweep.yaml results.csv table.csv timings.csv failures.csv; do
  [ ! -f "$src/$f" ] || cp "$src/$f" "$tmp/"
done
if [ -d "$src/inputs" ]; then
  cp -r "$src/inputs" "$tmp/"
  rm -f "$tmp"/inputs/*.origin  # the absolute paths of the files copied, true on this machine only
fi
kept=0 total=0
for run in "$src"/runs/*/; do
  [ -d "$run" ] || continue
  total=$((total + 1))
  id=$(basename "$run")
  grep -q '"status": "done"' "$run/sweep_run.json" 2>/dev/null || continue
  mkdir -p "$tmp/runs/$id"
  cp "$run/scenario.yaml" "$run/summary.json" "$run/sweep_run.json" "$tmp/runs/$id/"
  # shellcheck disable=SC2254  # the pattern is meant to match
  if [ -n "$timeseries" ] && [ -f "$run/timeseries.csv" ]; then
    case $id in $timeseries) cp "$run/timeseries.csv" "$tmp/runs/$id/" ;; esac
  fi
  kept=$((kept + 1))
done
rm -rf "$dst"
mv "$tmp" "$dst"
trap - EXIT
echo "study_record: $dst: $kept of $total runs finished and kept ($(du -sh "$dst" | cut -f1))"
