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
# The archives carry the project's name, one per exported target.
for name in engine scenario checkpoints setup atomic_write; do
  test -f "$work/prefix/lib/libthermodem_$name.a" || { echo "not installed: lib/libthermodem_$name.a"; exit 1; }
done
if ls "$work"/prefix/lib/libdem*.a > /dev/null 2>&1; then echo "an archive of the generic name libdem*.a is installed"; exit 1; fi
# Only public headers: none whose opening comment says it is internal (to a library, or for
# tests only) is installed, and every header an installed header includes is installed too.
inc="$work/prefix/include"
internal=$(find "$inc/thermodem" -name '*.hpp' | sort | while read -r h; do
             if sed '/#pragma once/q' "$h" | grep -qE "[Ii]nternal to|For tests only|Include only from"; then echo "$h"; fi
           done)
[ -z "$internal" ] || { echo "internal headers installed: $internal"; exit 1; }
missing=$(grep -rhoE '#include "thermodem/[^"]+"' "$inc/thermodem" | sed -E 's/#include "(.*)"/\1/' | sort -u |
          while read -r h; do test -f "$inc/$h" || echo "$h"; done)
[ -z "$missing" ] || { echo "installed headers include headers that are not installed: $missing"; exit 1; }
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
