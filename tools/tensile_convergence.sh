#!/usr/bin/env bash
# E_M and nu_M of the tensile_glass scenario against sample size and seed (paper Fig. 11):
# the same micro parameters on refined samples of one 2.2 mm cube, four seeds per size.
# Usage: tools/tensile_convergence.sh [OUT_DIR] [SIZES...]   (runs two samples at a time)
set -euo pipefail
cd "$(dirname "$0")/.."
out=${1:-out/tensile_convergence}
shift || true
sizes=${*:-2000 10000 20000}
bin=build/bin/thermodem
mkdir -p "$out"
jobs=()
for n in $sizes; do
  for seed in 1 2 3 4; do
    jobs+=("$n $seed")
  done
done
printf '%s\n' "${jobs[@]}" | xargs -P 2 -L 1 bash -c '
  n=$0; seed=$1
  '"$bin"' run scenarios/validation/tensile_glass.yaml --threads 1 --out '"$out"'/n${n}_s${seed} \
    --set sample.build.elements=$n --set seed=$seed --set sample.build.seed=$seed >'"$out"'/n${n}_s${seed}.log 2>&1 \
    || { echo "run n=$n seed=$seed failed, see '"$out"'/n${n}_s${seed}.log"; exit 255; }'
python3 tools/convergence_table.py "$out"
