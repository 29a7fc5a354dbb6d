#!/bin/sh
# ctest plot_thermal.profiles_and_critical: tools/plot_thermal.py on small runs made here.
#   profiles: two conduction_slab.yaml runs (500 elements, 0.02 s and 0.05 s), their final ParaView
#             snapshots against the slab series;
#   critical: a sweep of quench_glass.yaml over two quench temperatures (300 elements, the stages
#             shortened), its results.csv.
# Each PNG must be written anew (a PNG file, printed by the tool); the critical table must have
# the sweep's two dT; a missing input exits 2 naming the file or folder.
# Usage: plot_thermal_test.sh THERMODEM PYTHON SOURCE_DIR WORK_DIR
set -eu
bin=$1 py=$2 src=$3 work=$4
fail() { echo "FAIL: $*" >&2; exit 1; }
is_png() { [ "$(head -c 8 "$1" | od -An -c | tr -d ' ')" = '211PNG\r\n032\n' ]; }

rm -rf "$work"
mkdir -p "$work"
for t in 0.02 0.05; do
  "$bin" run "$src/scenarios/validation/conduction_slab.yaml" --out "$work/slab_$t" --threads 1 --quiet \
    --set sample.build.elements=500 --set "stages[0].thermal.duration_s=$t" \
    --set "stages[0].thermal.iterations_per_step=1" --set output.snapshots_every_iterations=1 > "$work/slab_$t.log" 2>&1 || { cat "$work/slab_$t.log"; fail "slab run $t"; }
done
"$py" "$src/tools/plot_thermal.py" profiles "$work/profiles.png" "$work/slab_0.02" "$work/slab_0.05" \
  > "$work/profiles.out" 2>&1 || { cat "$work/profiles.out"; fail "plot_thermal.py profiles"; }
grep -qx "$work/profiles.png" "$work/profiles.out" || fail "profiles: the PNG's path not printed"
is_png "$work/profiles.png" || fail "profiles.png is not a PNG"

cat > "$work/sweep.yaml" <<EOF
scenario: $src/scenarios/thermal_shock/quench_glass.yaml
set:
  sample.build.elements: 300
  stages[0].thermal.duration_s: 0.02
  stages[1].thermal.duration_s: 0.1
  stages[2].relax.iterations: 200
vary:
  temperature.initial_K: [293.15, 493.15]
EOF
"$bin" sweep "$work/sweep.yaml" --out "$work/sweep" --jobs 1 --threads-per-run 1 > "$work/sweep.log" 2>&1 ||
  { cat "$work/sweep.log"; fail "the sweep"; }
"$py" "$src/tools/plot_thermal.py" critical "$work/critical.png" "$work/sweep" > "$work/critical.out" 2>&1 ||
  { cat "$work/critical.out"; fail "plot_thermal.py critical"; }
cat "$work/critical.out"
grep -qx "$work/critical.png" "$work/critical.out" || fail "critical: the PNG's path not printed"
is_png "$work/critical.png" || fail "critical.png is not a PNG"
grep -qx '| dT \[K\] | 0 | 200 |' "$work/critical.out" || fail "critical: the table's dT are not the sweep's 0 and 200 K"

# Bad input: exit 2, naming what is missing.
expect_2() {
  what=$1 name=$2
  shift 2
  set +e
  "$py" "$src/tools/plot_thermal.py" "$@" 2> "$work/bad.err" > /dev/null
  rc=$?
  set -e
  [ "$rc" -eq 2 ] || { cat "$work/bad.err"; fail "$what: exit $rc, not 2"; }
  grep -qF "$name" "$work/bad.err" || { cat "$work/bad.err"; fail "$what: the message does not name $name"; }
}
mkdir -p "$work/empty"
expect_2 "critical without results.csv" "$work/empty/results.csv" critical "$work/bad.png" "$work/empty"
expect_2 "profiles without a summary" "$work/empty/summary.json" profiles "$work/bad.png" "$work/empty"
[ ! -e "$work/bad.png" ] || fail "a PNG written for bad input"
echo "plot_thermal.py: profiles and critical drawn from the runs made here; bad input exits 2 naming it"
