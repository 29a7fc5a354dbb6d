#!/bin/sh
# The package as an outside project sees it: `cmake --install` into a fresh prefix, then
# examples/embedding configured against it (find_package(thermodem)), built, and run on a
# small single-phase sample: cooled by 200 K, then held for a step (the stepper relaxes it), its
# strains must equal the beams' free expansion alpha_mu * dT within 1 % on each axis, the
# criterion of the paper's free-expansion check (scenarios/validation/free_expansion.yaml).
# On 400 elements the face sets are a few dozen elements, so an axis may sit some 0.2 % off.
# Usage: outside_project_test.sh BUILD_DIR SOURCE_DIR WORK_DIR
set -eu
build=$1 src=$2 work=$3
rm -rf "$work"
mkdir -p "$work"
cmake --install "$build" --prefix "$work/prefix" > "$work/install.log"
test -f "$work/prefix/include/thermodem/stepper/stepper.hpp"
test -f "$work/prefix/lib/cmake/thermodem/thermodemConfig.cmake"
for f in "$work"/prefix/share/thermodem/fmu/thermodem.fmu "$work"/prefix/share/thermodem/fmu/thermodem-fmi3.fmu; do
  test -f "$f" || { echo "not installed: $f"; exit 1; }
done
# Configured with no path into the source or build tree: only the installed package.
cmake -S "$src/examples/embedding" -B "$work/build" -DCMAKE_PREFIX_PATH="$work/prefix" > "$work/configure.log" 2>&1 ||
  { cat "$work/configure.log"; exit 1; }
cmake --build "$work/build" -j 2 > "$work/build.log" 2>&1 || { cat "$work/build.log"; exit 1; }
# The determinism flag reaches the outside program's compile line through the target.
grep -rq -- "-ffp-contract=off" "$work/build/CMakeFiles/free_expansion.dir/flags.make" ||
  { echo "-ffp-contract=off is not on the outside program's compile line"; exit 1; }
"$work/build/free_expansion" "$src/scenarios/validation/free_expansion.yaml" \
  sample.build.elements=400 sample.build.box_side_m=0.75e-3 > "$work/out.txt"
cat "$work/out.txt"
awk -F': ' '/^free expansion:/ { found = 1; d = $NF + 0; if (d > 1e-2) { print "relative difference " d " > 1e-2"; exit 1 } }
            END { if (!found) { print "no free expansion line"; exit 1 } }' "$work/out.txt"
# Bad input: exit 2 and the scenario's name in the message.
if "$work/build/free_expansion" "$src/scenarios/validation/free_expansion.yaml" sample.build.elements=-3 2> "$work/err.txt"; then
  echo "a negative element count was accepted"; exit 1
else
  rc=$?
fi
[ "$rc" -eq 2 ] || { echo "exit $rc for bad input, expected 2"; cat "$work/err.txt"; exit 1; }
grep -q "elements" "$work/err.txt"
echo "outside project: built against $work/prefix and passed"
