#!/bin/sh
# ctest plot_sweep.two_seeds: tools/plot_sweep.py on a 2-run sweep (the paper's two_phase.yaml at
# 200 elements, 30 % inclusions, seeds 1 and 2). What it drew (the JSON beside the PNG) must be
# table.csv's means, sample standard deviations and counts, results.csv's single runs and the
# Hashin-Shtrikman bounds of the table, with the headers' units; --x seed draws the single runs;
# a column or key the sweep lacks, or a folder that is no sweep, is exit 2 naming it.
# Usage: plot_sweep_test.sh THERMODEM PYTHON SOURCE_DIR WORK_DIR
set -eu
bin=$1 py=$2 src=$3 work=$4
plot="$src/tools/plot_sweep.py"
fail() { echo "FAIL: $*" >&2; exit 1; }

rm -rf "$work"
mkdir -p "$work"
cat > "$work/sweep.yaml" <<YAML
scenario: $src/scenarios/paper/two_phase.yaml
set: {sample.build.elements: 200, sample.build.box_side_m: 5.972e-4}
vary:
  sample.inclusions.volume_fraction: [0.30]
  seed: [1, 2]
YAML
"$bin" sweep "$work/sweep.yaml" --out "$work/study" --jobs 2 --checkpoint-seconds 0 > "$work/sweep.log" 2>&1 ||
  { cat "$work/sweep.log"; fail "the sweep failed"; }

"$py" "$plot" "$work/study" E_M_Pa alpha_M_per_K.mean --out "$work/png/E_alpha.png" > "$work/plot.out" 2>&1 ||
  { cat "$work/plot.out"; fail "plot_sweep.py exited $?"; }
cat "$work/plot.out"
grep -qx "$work/png/E_alpha.png" "$work/plot.out" || fail "the PNG path not printed"
[ "$(head -c 8 "$work/png/E_alpha.png" | od -An -tx1 | tr -d ' \n')" = 89504e470d0a1a0a ] || fail "not a PNG"
"$py" - "$work/png/E_alpha.json" "$work/study" <<'PY' || fail "what plot_sweep.py drew is not the tables"
import csv, json, math, sys
drawn = json.load(open(sys.argv[1]))
def table(name):
    rows = list(csv.reader(open(f"{sys.argv[2]}/{name}", newline="")))
    return [{h.split(" [")[0]: v for h, v in zip(rows[0], r)} for r in rows[1:]], rows[0]
results, rheader = table("results.csv")
groups, theader = table("table.csv")
assert len(results) == 2 and len(groups) == 1, (len(results), len(groups))
assert drawn["x"] == "sample.inclusions.volume_fraction" and drawn["x_unit"] == "1", drawn["x"]
assert drawn["grouped_by"] == [], drawn["grouped_by"]
E, alpha = drawn["panels"]
assert E["column"] == "E_M_Pa" and E["unit"] == "Pa" and E["shown_as"] == "GPa", E
assert alpha["unit"] == "1/K" and alpha["shown_as"] == "10⁻⁶ 1/K", alpha
for p in (E, alpha):
    (g,) = p["groups"]
    c = p["column"]
    assert g["x"] == [0.3], g["x"]
    assert g["mean"] == [float(groups[0][c + ".mean"])] and g["sd"] == [float(groups[0][c + ".sd"])], g
    assert g["count"] == [2], g["count"]
    runs = [float(r[c]) for r in results]
    assert g["runs"]["y"] == runs, (g["runs"], runs)
    # The table's mean and sample sd are those of the two runs (round-off of two doubles).
    m, s = sum(runs) / 2, abs(runs[0] - runs[1]) / math.sqrt(2)
    assert abs(g["mean"][0] - m) <= 1e-15 * abs(m) and abs(g["sd"][0] - s) <= 1e-12 * abs(m), (g, m, s)
    assert s > 0, "two seeds gave the same value"
assert E["bounds"]["keys"] == ["E_lower_Pa", "E_upper_Pa"], E["bounds"]
assert E["bounds"]["lower"] == [float(groups[0]["E_lower_Pa.mean"])], E["bounds"]
assert E["bounds"]["lower"][0] < E["bounds"]["upper"][0]
assert alpha["bounds"]["keys"] == ["alpha_lower_per_K", "alpha_upper_per_K"], alpha["bounds"]
print("plot_sweep: the drawn means, sds, runs and bounds are the tables'")
PY

# The seeds on the x axis: the single runs, no averaging.
"$py" "$plot" "$work/study" broken_bonds --x seed --out "$work/png/seed.png" > /dev/null || fail "--x seed"
"$py" -c "
import json, sys
d = json.load(open(sys.argv[1]))
(g,) = d['panels'][0]['groups']
assert g['x'] == [1.0, 2.0] and 'mean' not in g, g
assert d['grouped_by'] == ['sample.inclusions.volume_fraction'], d['grouped_by']
" "$work/png/seed.json" || fail "--x seed did not draw the single runs"

# refuse ARGS PATTERN: exit 2, the pattern and the folder in the message.
refuse() {
  pattern=$1
  shift
  set +e
  "$py" "$plot" "$@" > /dev/null 2> "$work/refuse.err"
  rc=$?
  set -e
  cat "$work/refuse.err"
  [ "$rc" -eq 2 ] || fail "exit $rc (expected 2) for $*"
  grep -qF -- "$pattern" "$work/refuse.err" || fail "the message for $* does not name '$pattern'"
  grep -qF -- "$1" "$work/refuse.err" || fail "the message does not name the folder $1"
}
refuse "no column 'E_M'" "$work/study" E_M
refuse "'materials.interface_bonds' is not a varied key" "$work/study" E_M_Pa --x materials.interface_bonds
refuse "no results.csv" "$work/study/runs" E_M_Pa
echo "plot_sweep.py: the 2-run sweep drawn as its tables say; bad columns, keys and folders refused"
