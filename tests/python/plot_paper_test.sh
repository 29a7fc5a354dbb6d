#!/bin/sh
# ctest plot_paper.reduced_sweep: tools/plot_paper.py on a 4-run reduced Figures 14-16 sweep (the
# paper's two_phase.yaml at 200 elements in a cube of side 2.2 mm * (200/10000)^(1/3), the element
# size of its 10,000-element sample; 30 % and 45 % inclusions, unbreakable and breakable glass, one seed).
# It must write Figures 14, 15 and 16 as PNGs and print each path, also with the softening rule's
# damaged runs beside them, and the damaged resolution figure from one damaged resolution folder and with
# a folder of a glass calibrated at its resolution beside it (paper_tables.py: their rows, S_G, and on
# the recorded folders the fixed glass's series and the change with the resolution); folders it cannot draw (no
# sweep tables, an unrecognised study, a missing column) must give exit 2, a message naming the
# folder and the column, and no PNG.
# Usage: plot_paper_test.sh THERMODEM PYTHON SOURCE_DIR WORK_DIR
set -eu
bin=$1 py=$2 src=$3 work=$4
plot="$src/tools/plot_paper.py"
fail() { echo "FAIL: $*" >&2; exit 1; }

rm -rf "$work"
mkdir -p "$work"
cat > "$work/sweep.yaml" <<EOF
scenario: $src/scenarios/paper/two_phase.yaml
set: {sample.build.elements: 200, sample.build.box_side_m: 5.972e-4}
vary:
  materials.matrix.sigma_f_mu_Pa: [inf, ~]
  sample.inclusions.volume_fraction: [0.30, 0.45]
  seed: [1]
EOF
"$bin" sweep "$work/sweep.yaml" --out "$work/study" --jobs 2 --checkpoint-seconds 0 > "$work/sweep.log" 2>&1 ||
  { cat "$work/sweep.log"; fail "the sweep failed"; }

# The figures: exit 0, the three PNGs printed (and nothing else written), each a PNG image.
"$py" "$plot" "$work/study" --out "$work/png" > "$work/plot.out" 2> "$work/plot.err" ||
  { cat "$work/plot.err"; fail "plot_paper.py exited $? on the sweep"; }
cat "$work/plot.out"
for name in fig14_undamaged fig15_damaged fig16_thermal_strain; do
  f="$work/png/$name.png"
  grep -qx "$f" "$work/plot.out" || fail "$f not printed"
  [ "$(head -c 8 "$f" | od -An -tx1 | tr -d ' \n')" = 89504e470d0a1a0a ] || fail "$f is not a PNG"
  # A drawn figure of two panels is wider than 800 pixels (IHDR width, bytes 17-20).
  width=$(od -An -tu1 -j16 -N4 "$f" | awk '{print $1 * 16777216 + $2 * 65536 + $3 * 256 + $4}')
  [ "$width" -gt 800 ] || fail "$f is $width pixels wide"
done
[ "$(ls "$work/png" | wc -l)" -eq 3 ] || fail "$(ls "$work/png") in $work/png, expected 3 PNGs"

# refuse DIR STDERR_PATTERN: exit 2, the pattern in the message, no PNG written.
refuse() {
  rm -rf "$work/png_bad"
  set +e
  "$py" "$plot" "$1" --out "$work/png_bad" > /dev/null 2> "$work/refuse.err"
  rc=$?
  set -e
  cat "$work/refuse.err"
  [ "$rc" -eq 2 ] || fail "exit $rc (expected 2) for $1"
  grep -qF -- "$2" "$work/refuse.err" || fail "the message for $1 does not name '$2'"
  grep -qF -- "$1" "$work/refuse.err" || fail "the message does not name the folder $1"
  [ ! -e "$work/png_bad" ] || fail "PNGs written for $1"
}
refuse "$work/study/runs" "no results.csv"
# A table.csv without the bounds' columns.
mkdir -p "$work/no_bounds"
cp "$work/study/results.csv" "$work/study/sweep.yaml" "$work/no_bounds/"
"$py" -c "
import csv, sys
rows = list(csv.reader(open(sys.argv[1], newline='')))
keep = [i for i, h in enumerate(rows[0]) if not h.startswith('E_lower_Pa.')]
csv.writer(open(sys.argv[2], 'w', newline='')).writerows([[r[i] for i in keep] for r in rows])
" "$work/study/table.csv" "$work/no_bounds/table.csv"
refuse "$work/no_bounds" "no column 'E_lower_Pa.mean'"
# A sweep that varies other keys: not one of the paper's studies.
mkdir -p "$work/other"
cp "$work/study/table.csv" "$work/study/sweep.yaml" "$work/other/"
sed '1s/materials\.matrix\.sigma_f_mu_Pa,/materials.matrix.E_mu_Pa,/; 1s/sample\.inclusions\.volume_fraction \[1\],/sample.inclusions.mean_radius_m [m],/' \
  "$work/study/results.csv" > "$work/other/results.csv"
refuse "$work/other" "study not recognised"
# Two folders of the same study: the second would overwrite the first's figures.
set +e
"$py" "$plot" "$work/study" "$work/study" --out "$work/png_bad" > /dev/null 2>&1
rc=$?
set -e
[ "$rc" -eq 2 ] || fail "exit $rc (expected 2) for the same study twice"
[ ! -e "$work/png_bad" ] || fail "PNGs written for the same study twice"

# The softening rule's damaged runs beside the paper's (scenarios/paper/fig15_16_softening.yaml's study,
# reduced as above): the two folders drawn together give the same three figures, one series per rule;
# paper_tables.py titles each folder's Figure 15 table with its rule and the glass's sigma_f_mu.
cat > "$work/softening.yaml" <<EOF
scenario: $src/scenarios/paper/two_phase.yaml
set: {sample.build.elements: 200, sample.build.box_side_m: 5.972e-4, failure.rule: softening,
      materials.matrix.file: $src/scenarios/materials/glass_softening.yaml}
vary:
  materials.matrix.sigma_f_mu_Pa: [~]
  sample.inclusions.volume_fraction: [0.30, 0.45]
  seed: [1]
EOF
"$bin" sweep "$work/softening.yaml" --out "$work/softening" --jobs 2 --checkpoint-seconds 0 > "$work/softening.log" 2>&1 ||
  { cat "$work/softening.log"; fail "the softening sweep failed"; }
"$py" "$plot" "$work/study" "$work/softening" --out "$work/png_rules" > "$work/plot_rules.out" 2>&1 ||
  { cat "$work/plot_rules.out"; fail "plot_paper.py failed on the two rules' folders"; }
for name in fig14_undamaged fig15_damaged fig16_thermal_strain; do
  grep -qx "$work/png_rules/$name.png" "$work/plot_rules.out" || fail "$name.png not printed: $(cat "$work/plot_rules.out")"
done
"$py" "$src/tools/paper_tables.py" "$work/study" "$work/softening" > "$work/rules.md" 2>&1 ||
  { cat "$work/rules.md"; fail "paper_tables.py failed on the two rules' folders"; }
for title in "**Figure 15** (paper's rule (eq. 14), σ_fµ 34.36 MPa" "**Figure 15** (softening rule, σ_fµ 30.10 MPa" \
             "**Figure 16** (softening rule"; do
  grep -qF -- "$title" "$work/rules.md" || fail "paper_tables.py printed no table '$title': $(cat "$work/rules.md")"
done
# One resolution of a damaged resolution study (damage_resolution_softening_*.yaml: the fraction and the
# seed varied, the glass breakable): resolution_damaged.png, and its table row holds the run's E_M; the
# same study with unbreakable glass is refused.
cat > "$work/damage_res.yaml" <<EOF
scenario: $src/scenarios/paper/two_phase.yaml
set: {sample.build.elements: 200, sample.build.box_side_m: 5.972e-4, failure.rule: softening}
vary:
  sample.inclusions.volume_fraction: [0.30]
  seed: [1]
EOF
"$bin" sweep "$work/damage_res.yaml" --out "$work/damage_res" --checkpoint-seconds 0 > "$work/damage_res.log" 2>&1 ||
  { cat "$work/damage_res.log"; fail "the damaged resolution sweep failed"; }
"$py" "$plot" "$work/damage_res" --out "$work/png_damage_res" > "$work/plot_damage_res.out" 2>&1 ||
  { cat "$work/plot_damage_res.out"; fail "plot_paper.py failed on the damaged resolution sweep"; }
[ "$(ls "$work/png_damage_res")" = resolution_damaged.png ] || fail "$(ls "$work/png_damage_res") in $work/png_damage_res"
"$py" "$src/tools/paper_tables.py" "$work/damage_res" > "$work/damage_res.md" 2>&1 ||
  { cat "$work/damage_res.md"; fail "paper_tables.py failed on the damaged resolution sweep"; }
want=$("$py" -c "
import csv, sys
r = list(csv.DictReader(open(sys.argv[1], newline='')))[0]
print(f\"| 30 | softening rule | 34.36 | 200 | 1 | 0.05 | {float(r['E_M_Pa [Pa]']) * 1e-9:.2f} |\")
" "$work/damage_res/results.csv")
grep -qF -- "$want" "$work/damage_res.md" || fail "paper_tables.py: no row '$want' in $(cat "$work/damage_res.md")"
"$bin" sweep "$work/damage_res.yaml" --out "$work/undamaged_res" --checkpoint-seconds 0 \
  --set materials.matrix.sigma_f_mu_Pa=inf > "$work/undamaged_res.log" 2>&1 ||
  { cat "$work/undamaged_res.log"; fail "the unbreakable sweep failed"; }
refuse "$work/undamaged_res" "unbreakable glass"
# The same resolution with the glass calibrated at it (damage_resolution_softening_calibrated_*.yaml's
# study: glass_softening.yaml's calibration block said to be for 200 elements): its own series, the
# row's sigma_f_mu that file's, S_G the run's dissipated_crack_area_density_per_m; the fixed glass's row
# as before. Its material copy in inputs/ gone: exit 2 naming the folder and the key.
sed 's/^  search_elements: \[10000\]$/  search_elements: [200]/' "$src/scenarios/materials/glass_softening.yaml" \
  > "$work/glass_softening_200.yaml"
grep -qx '  search_elements: \[200\]' "$work/glass_softening_200.yaml" || fail "no search_elements in glass_softening.yaml"
sed "s|failure.rule: softening}|failure.rule: softening, materials.matrix.file: $work/glass_softening_200.yaml}|" \
  "$work/damage_res.yaml" > "$work/damage_res_cal.yaml"
"$bin" sweep "$work/damage_res_cal.yaml" --out "$work/damage_res_cal" --checkpoint-seconds 0 > "$work/damage_res_cal.log" 2>&1 ||
  { cat "$work/damage_res_cal.log"; fail "the calibrated damaged resolution sweep failed"; }
"$py" "$plot" "$work/damage_res" "$work/damage_res_cal" --out "$work/png_damage_cal" > "$work/plot_damage_cal.out" 2>&1 ||
  { cat "$work/plot_damage_cal.out"; fail "plot_paper.py failed on the fixed and the calibrated glass"; }
"$py" "$src/tools/paper_tables.py" "$work/damage_res" "$work/damage_res_cal" > "$work/damage_cal.md" 2>&1 ||
  { cat "$work/damage_cal.md"; fail "paper_tables.py failed on the fixed and the calibrated glass"; }
row() {  # row FOLDER SIGMA_TEXT: the table row of the folder's one run, from its results.csv
  "$py" -c "
import csv, sys
r = list(csv.DictReader(open(sys.argv[1], newline='')))[0]
cells = [float(r['E_M_Pa [Pa]']) * 1e-9, float(r['alpha_M_damaged_per_K.mean [1/K]']) * 1e6, float(r['damage [1]']) * 100]
sg = r.get('dissipated_crack_area_density_per_m [1/m]')
print(f'| 30 | softening rule | {sys.argv[2]} | 200 | 1 | 0.05 | {cells[0]:.2f} | {cells[1]:.3f} | {cells[2]:.2f} | '
      f\"{float(r['crack_area_density_per_m [1/m]']):.0f} | {float(sg):.0f} |\" if sg else 'no S_G column')
" "$1/results.csv" "$2"
}
for want in "$(row "$work/damage_res" 34.36)" "$(row "$work/damage_res_cal" "30.10 (calibrated per resolution)")"; do
  grep -qxF -- "$want" "$work/damage_cal.md" || fail "paper_tables.py: no row '$want' in $(cat "$work/damage_cal.md")"
done
rm -r "$work/damage_res_cal/inputs"
refuse "$work/damage_res_cal" "materials.matrix.file"
# The records: res10k's glass.yaml is calibrated at 10,000 elements but runs at 33,000 in res33k too,
# so the paper's rule keeps its one fixed-glass series; the records predate S_G; the change of E_M
# from 10k to 33k at 30 % is that of the two folders' seed means.
rec="$src/docs/paper/data"
"$py" "$src/tools/paper_tables.py" "$rec/res10k" "$rec/res33k" "$rec/damage_resolution_softening_10k" \
  "$rec/damage_resolution_softening_33k" > "$work/records.md" 2>&1 || { cat "$work/records.md"; fail "paper_tables.py failed on the records"; }
grep -qF "| 30 | paper's rule (eq. 14) | 34.36 | 33,000 | 2 | 0.0335 |" "$work/records.md" || fail "no res33k row in $(cat "$work/records.md")"
! grep -qF "calibrated per resolution" "$work/records.md" || fail "a fixed glass drawn as calibrated: $(cat "$work/records.md")"
want=$("$py" -c "
import csv, sys
E = [float(next(r for r in csv.DictReader(open(f, newline='')) if r['sample.inclusions.volume_fraction [1]'] == '0.30')['E_M_Pa.mean [Pa]'])
     for f in sys.argv[1:]]
print(f'| softening rule, σ_fµ 31.06 MPa | 30 | 10k → 33k | {(E[1] / E[0] - 1) * 100:+.2f} ± ')
" "$rec/damage_resolution_softening_10k/table.csv" "$rec/damage_resolution_softening_33k/table.csv")
grep -qF -- "$want" "$work/records.md" || fail "paper_tables.py: no drift row '$want' in $(cat "$work/records.md")"
line=$(grep -F "| 30 | softening rule | 31.06 | 10,000 | 2 | 0.00625 |" "$work/records.md") || fail "no 10k softening row in the records"
case $line in *" | — |") ;; *) fail "S_G not '—' in the records' row $line" ;; esac

# The single inclusion against Selsing (scenarios/paper/selsing_resolution.yaml's study) on two
# 400-element runs, one per interface rule: selsing_resolution.png, and no E_M_Pa needed.
cat > "$work/selsing.yaml" <<EOF
scenario: $src/scenarios/validation/selsing.yaml
set:
  sample.build.elements: 400
  sample.build.box_side_m: 1.2e-3
  stages[0].dilatometry.dT_per_iteration_K: 0.5
  stages[0].dilatometry.relax_iterations: 300
vary:
  materials.interface_bonds: [series, matrix]
EOF
"$bin" sweep "$work/selsing.yaml" --out "$work/selsing" --jobs 2 --checkpoint-seconds 0 > "$work/selsing.log" 2>&1 ||
  { cat "$work/selsing.log"; fail "the Selsing sweep failed"; }
"$py" "$plot" "$work/selsing" --out "$work/png_selsing" > "$work/plot_selsing.out" 2>&1 ||
  { cat "$work/plot_selsing.out"; fail "plot_paper.py failed on the Selsing sweep"; }
grep -qx "$work/png_selsing/selsing_resolution.png" "$work/plot_selsing.out" ||
  fail "selsing_resolution.png not printed: $(cat "$work/plot_selsing.out")"
[ "$(ls "$work/png_selsing")" = selsing_resolution.png ] || fail "$(ls "$work/png_selsing") in $work/png_selsing"
# The calibration convergence (scenarios/paper/fig10_11_calibration.yaml's study) on two runs of
# 200 and 300 elements: fig11_calibration.png, and fig10_tensile.png from the run whose
# timeseries.csv is there (every run's here).
cat > "$work/calibration.yaml" <<EOF
scenario: $src/scenarios/paper/tensile_glass.yaml
set: {sample.build.box_side_m: 5.972e-4}
vary:
  sample.build.elements: [200, 300]
EOF
"$bin" sweep "$work/calibration.yaml" --out "$work/calibration" --jobs 2 --checkpoint-seconds 0 > "$work/calibration.log" 2>&1 ||
  { cat "$work/calibration.log"; fail "the calibration sweep failed"; }
"$py" "$plot" "$work/calibration" --out "$work/png_calibration" > "$work/plot_calibration.out" 2>&1 ||
  { cat "$work/plot_calibration.out"; fail "plot_paper.py failed on the calibration sweep"; }
for name in fig11_calibration fig10_tensile; do
  grep -qx "$work/png_calibration/$name.png" "$work/plot_calibration.out" ||
    fail "$name.png not printed: $(cat "$work/plot_calibration.out")"
done
# tools/paper_tables.py on both sweeps: the Figure 14 row at 30 % holds that run's E_M of
# results.csv (one seed: the mean is the run's value) and its place against the bounds.
"$py" "$src/tools/paper_tables.py" "$work/study" "$work/selsing" > "$work/tables.md" 2> "$work/tables.err" ||
  { cat "$work/tables.err"; fail "paper_tables.py failed"; }
want=$("$py" -c "
import csv, sys
rows = list(csv.DictReader(open(sys.argv[1], newline='')))
r = [r for r in rows if r['sample.inclusions.volume_fraction [1]'] == '0.30' and r['materials.matrix.sigma_f_mu_Pa'] == 'inf'][0]
E, lo, hi = (float(r[k]) for k in ('E_M_Pa [Pa]', 'E_lower_Pa [Pa]', 'E_upper_Pa [Pa]'))
print(f'| 30 | 1/1 | {E * 1e-9:.1f} | [{lo * 1e-9:.1f}, {hi * 1e-9:.1f}] | ' + ('in' if lo <= E <= hi else ('below' if E < lo else 'above')))
" "$work/study/results.csv")
grep -qF -- "$want" "$work/tables.md" || fail "paper_tables.py: no row '$want' in $(cat "$work/tables.md")"
for title in "**Figure 14**" "**Figure 15**" "**Figure 16**" "**Selsing**"; do
  grep -qF -- "$title" "$work/tables.md" || fail "paper_tables.py printed no $title table"
done
# The quasi-static check (paper_tables.py --rate-check): a two-seed resolution sweep at 200 elements
# and its seed 1 at half the rates per iteration; the row pairs that seed's two runs.
cat > "$work/res.yaml" <<EOF
scenario: $src/scenarios/paper/two_phase.yaml
set: {sample.build.elements: 200, sample.build.box_side_m: 5.972e-4, materials.matrix.sigma_f_mu_Pa: inf}
vary:
  materials.interface_bonds: [series]
  seed: [1, 2]
EOF
"$bin" sweep "$work/res.yaml" --out "$work/res" --jobs 2 --checkpoint-seconds 0 > "$work/res.log" 2>&1 ||
  { cat "$work/res.log"; fail "the resolution sweep failed"; }
"$bin" sweep "$work/res.yaml" --out "$work/res_half" --jobs 2 --checkpoint-seconds 0 --set seed=1 \
  --set 'stages[0].dilatometry.dT_per_iteration_K=0.025' \
  --set 'stages[1].tensile.displacement_per_iteration_m=1.0e-11' > "$work/res_half.log" 2>&1 ||
  { cat "$work/res_half.log"; fail "the halved-rate sweep failed"; }
"$py" "$src/tools/paper_tables.py" "$work/res" --rate-check "$work/res" "$work/res_half" > "$work/rate.md" 2>&1 ||
  { cat "$work/rate.md"; fail "paper_tables.py --rate-check failed"; }
want=$("$py" -c "
import csv, sys
E = [float([r for r in csv.DictReader(open(f, newline='')) if r['seed [1]'] == '1'][0]['E_M_Pa [Pa]'])
     for f in sys.argv[1:]]
print(f'| series | undamaged | 1 | {E[0] * 1e-9:.2f} / {E[1] * 1e-9:.2f} | {(E[1] / E[0] - 1) * 100:+.2f} % |')
" "$work/res/results.csv" "$work/res_half/results.csv")
grep -qF -- "$want" "$work/rate.md" || fail "paper_tables.py --rate-check: no row with '$want' in $(cat "$work/rate.md")"
echo "plot_paper.py: 3 figures from the 4-run sweep and with the softening rule's 2 runs beside it, resolution_damaged.png from one run and with a calibrated glass's run beside it, the Selsing figure from 2 runs, Figures 10 and 11 from 2 runs; the bad inputs refused with exit 2; the rate check pairs the halved run with its seed"
