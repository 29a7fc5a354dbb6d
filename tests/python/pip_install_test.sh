#!/bin/sh
# ctest python.pip_install: `pip install --no-build-isolation .` from the checkout into a fresh
# venv made with --system-site-packages (Debian's numpy; no network), the module built in this
# build folder (THERMODEM_CMAKE_BUILD_DIR: setup.py's build_ext builds the target
# thermodem_python there), then, from another folder, `import thermodem` is the venv's and the
# example of docs/python.md runs as written (its scenario path reached through a link).
# Usage: pip_install_test.sh PYTHON SOURCE_DIR BUILD_DIR WORK_DIR
set -eu
py=$1 src=$2 build=$3 work=$4
fail() { echo "FAIL: $*" >&2; exit 1; }
rm -rf "$work"
mkdir -p "$work/elsewhere"
"$py" -m venv --system-site-packages "$work/venv" || fail "python3 -m venv (Debian's python3-venv)"
# pip builds in the checkout: its own files (build/lib*, build/bdist*, *.egg-info) go to the
# source tree's build/ and the ignored thermodem.egg-info.
THERMODEM_CMAKE_BUILD_DIR="$build" PIP_NO_INDEX=1 "$work/venv/bin/python" -m pip install --no-build-isolation \
  --no-deps "$src" > "$work/pip.log" 2>&1 || { cat "$work/pip.log"; fail "pip install"; }
tail -1 "$work/pip.log"
# The example of docs/python.md: the first code block that imports thermodem, as written.
"$py" - "$src/docs/python.md" "$work/elsewhere/example.py" <<'PY'
import re, sys
text = open(sys.argv[1], encoding="utf-8").read()
blocks = re.findall(r"((?:^    .*\n|^\n)+)", text, re.M)
code = next(b for b in blocks if "import thermodem\n" in b and "Stepper(" in b)
open(sys.argv[2], "w").write("\n".join(line[4:] for line in code.strip("\n").split("\n")) + "\n")
PY
ln -s "$src/scenarios" "$work/elsewhere/scenarios"
cd "$work/elsewhere"
env -u PYTHONPATH "$work/venv/bin/python" -c "
import sys, thermodem
assert thermodem.__file__.startswith(sys.argv[1]), thermodem.__file__
print(thermodem.__file__, thermodem.__version__)
" "$work/venv/" || fail "import thermodem is not the venv's"
env -u PYTHONPATH "$work/venv/bin/python" example.py > example.out 2> example.err || { cat example.err; fail "the example of docs/python.md"; }
[ "$(wc -l < example.out)" -eq 43 ] || fail "the example printed $(wc -l < example.out) lines, expected 43"
test -s cooled.h5 || fail "the example wrote no cooled.h5"
tail -1 example.out
echo "pip install: the venv's thermodem runs the docs/python.md example from another folder"
