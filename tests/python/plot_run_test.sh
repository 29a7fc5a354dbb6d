#!/bin/sh
# ctest plot_run.default_and_cycle: tools/plot_run.py and tools/plot_history.py on three small runs,
# the bundled default (dilatometry with regressions, then a frozen tensile test; 400 elements in
# the default's element size), the thermal cycle (a schedule of three legs; 400 elements) and
# a cooling and heating (two legs).
# tests/python/plot_run_check.py compares what plot_run.py drew (plots/plots.json: the break
# count, the bounds, the regressions, the first break, the damage, the legs) with summary.json,
# breaks.csv, history.csv and the run's printed headline; every PNG must be in the run's plots/.
# A run folder without summary.json and checkpoints (a killed run) still gets its plots.
# Usage: plot_run_test.sh THERMODEM PYTHON SOURCE_DIR WORK_DIR
set -eu
bin=$1 py=$2 src=$3 work=$4
fail() { echo "FAIL: $*" >&2; exit 1; }
small="--set sample.build.elements=400 --set sample.build.box_side_m=7.524e-4 --set sample.inclusions.mean_radius_m=150e-6"
# Ramps of 0.2 K per iteration (the scenarios' 0.05 K: four times the iterations, same figures).

rm -rf "$work"
mkdir -p "$work"
# shellcheck disable=SC2086
"$bin" run "$src/scenarios/default.yaml" --out "$work/default" --threads 1 $small \
  --set 'stages[0].dilatometry.dT_per_iteration_K=0.2' > "$work/default.log" 2>&1 ||
  { cat "$work/default.log"; fail "the default run failed"; }
# shellcheck disable=SC2086
"$bin" run "$src/scenarios/thermal_cycle.yaml" --out "$work/cycle" --threads 1 $small --checkpoint-at 4300 \
  --set 'stages[0].schedule.max_dT_per_iteration_K=0.2' \
  > "$work/cycle.log" 2>&1 || { cat "$work/cycle.log"; fail "the cycle run failed"; }

# A heating after the cooling (450 -> 20 -> 450 C) at the scenario's 0.05 K per iteration: its
# breaks plot once failed in savefig (a NaN legend stand-in in the section, measured by
# bbox_inches="tight").
# shellcheck disable=SC2086
"$bin" run "$src/scenarios/thermal_cycle.yaml" --out "$work/back_and_forth" --threads 1 $small \
  --set 'stages[0].schedule.points=[[0, 723.15], [4300, 293.15], [8600, 723.15]]' \
  > "$work/back_and_forth.log" 2>&1 || { cat "$work/back_and_forth.log"; fail "the 450 -> 20 -> 450 C run failed"; }

for run in default cycle back_and_forth; do
  "$py" "$src/tools/plot_run.py" "$work/$run" > "$work/$run.plot" 2>&1 || { cat "$work/$run.plot"; fail "plot_run.py $run"; }
  cat "$work/$run.plot"
  for f in $(grep '\.png$' "$work/$run.plot"); do
    case "$f" in "$work/$run/plots/"*) ;; *) fail "$f is not in $work/$run/plots/" ;; esac
  done
  "$py" "$src/tests/python/plot_run_check.py" "$work/$run" "$work/$run.log"
done
grep -qx "$work/default/plots/breaks.png" "$work/default.plot" || fail "no breaks.png for the default run"
grep -qx "$work/cycle/plots/schedule.png" "$work/cycle.plot" || fail "no schedule.png for the cycle run"
for name in schedule breaks; do
  grep -qx "$work/back_and_forth/plots/$name.png" "$work/back_and_forth.plot" || fail "no $name.png for 450 -> 20 -> 450 C"
done

# plot_history.py: the run folder and its history.h5 both draw into plots/, one line per leg.
"$py" "$src/tools/plot_history.py" "$work/cycle" > "$work/history.out" || fail "plot_history.py"
cat "$work/history.out"
[ "$(grep -c '^  leg ' "$work/history.out")" -eq 3 ] || fail "plot_history.py did not print 3 legs"
grep -qx "$work/cycle/plots/history.png" "$work/history.out" || fail "history.png not in plots/"
[ -z "$(find "$work" -path '*/checkpoints/*.png')" ] || fail "a PNG in a checkpoints/ folder"

# A killed run: only timeseries.csv and breaks.csv. Plots from the rows' stage names; the breaks
# at the elements' centres (no checkpoint gives the bonds' other ends), saying so.
mkdir -p "$work/killed"
cp "$work/default/timeseries.csv" "$work/default/breaks.csv" "$work/killed/"
"$py" "$src/tools/plot_run.py" "$work/killed" > "$work/killed.plot" 2>&1 || { cat "$work/killed.plot"; fail "plot_run.py on a killed run"; }
for name in dilatometry thermal_strain tensile breaks; do
  grep -qx "$work/killed/plots/$name.png" "$work/killed.plot" || fail "killed run: no $name.png"
done
"$py" -c "
import json, sys
p = json.load(open(sys.argv[1]))
assert p['breaks']['position'].startswith('breaking elements'), p['breaks']['position']
assert [s['type'] for s in p['stages']] == ['dilatometry', 'tensile'], p['stages']
" "$work/killed/plots/plots.json" || fail "killed run: plots.json"

# No timeseries.csv: exit 2 naming it.
set +e
"$py" "$src/tools/plot_run.py" "$work/nothing" 2> "$work/nothing.err"
rc=$?
set -e
[ "$rc" -eq 2 ] || fail "exit $rc for a folder without timeseries.csv"
grep -q "timeseries.csv" "$work/nothing.err" || fail "the message does not name timeseries.csv"
echo "plot_run.py: the default and cycle runs' plots match their records; plot_history.py into plots/"
