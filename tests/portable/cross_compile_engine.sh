#!/bin/sh
# The engine (libdem/, less the CGAL Delaunay step and the YAML reader) compiles for a non-x86
# target with the portable loops (core/isa.hpp): every source through a cross compiler.
# Usage: cross_compile_engine.sh CXX SOURCE_DIR INCLUDE_DIR OUT_DIR   (exit 77: no such compiler here)
# INCLUDE_DIR holds thermodem/ (the build tree's include/, the top-level CMakeLists.txt).
# libdem/static/ includes CHOLMOD's headers (libsuitesparse-dev, /usr/include/suitesparse).
set -eu
cxx=$1 src=$2 include=$3 out=$4
command -v "$cxx" >/dev/null 2>&1 || { echo "$cxx not found: skipped"; exit 77; }
mkdir -p "$out"
failed=0 count=0
for f in "$src"/libdem/*/*.cpp; do
  case $f in */builder/delaunay_bonds.cpp|*/scenario/*) continue ;; esac
  count=$((count + 1))
  obj="$out/$(basename "$f" .cpp).o"
  if ! "$cxx" -std=c++17 -O1 -Wall -Wextra -ffp-contract=off -fno-math-errno -fopenmp \
       -I"$include" -isystem /usr/include/eigen3 -isystem /usr/include/suitesparse -c "$f" -o "$obj" 2>"$obj.log"; then
    echo "FAILED: $f"; cat "$obj.log"; failed=$((failed + 1))
  elif grep -q "warning:" "$obj.log"; then
    cat "$obj.log"
  fi
done
echo "$cxx: $((count - failed)) of $count engine sources compiled"
[ "$failed" -eq 0 ]
