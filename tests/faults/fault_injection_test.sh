#!/bin/sh
# ctest faults.*: injected file-system faults on `thermodem run` (issue 21, docs/reliability.md).
#   disk_full   the run's folder on a tmpfs too small for the run: the checkpoint write that
#               meets the full disk fails with exit 1 and the system's reason, no crash, no
#               temporary file left; the newest checkpoint before it is whole (inspect reads
#               it) and `resume` from it, on a disk with room, ends with the bits of an
#               uninterrupted run (h5diff of final.h5 outside /meta)
#   read_only   --out on a read-only file system: exit 2 naming --out and the reason, before
#               anything runs
#   deleted     the checkpoints/ folder removed under a running run: the next checkpoint write
#               fails with exit 1 naming the file and the reason
# The file systems are tmpfs mounts in a private mount namespace (unshare -m as root, else
# unshare -rm as a user); where neither is allowed the test is skipped (exit 77).
# Usage: fault_injection_test.sh THERMODEM SOURCE_DIR WORK_DIR disk_full|read_only|deleted
set -eu
bin=$1 src=$2 work=$3 case=$4
fail() { echo "FAIL ($case): $*" >&2; exit 1; }
if [ -z "${THERMODEM_FAULT_NS:-}" ]; then
  if [ "$(id -u)" = 0 ]; then ns="-m"; else ns="-rm"; fi
  if ! unshare $ns true 2>/dev/null; then echo "SKIP: unshare $ns is not allowed here"; exit 77; fi
  THERMODEM_FAULT_NS=1 exec unshare $ns --propagation private sh "$0" "$@"
fi
scenario="$src/scenarios/default.yaml"
run() { "$bin" run "$scenario" --set sample.build.elements=400 --threads 1 --quiet "$@"; }
# expect_exit CODE LOG COMMAND...: runs COMMAND with stderr into LOG; its exit code must be CODE.
expect_exit() {
  want=$1 log=$2
  shift 2
  set +e
  "$@" > /dev/null 2> "$log"
  rc=$?
  set -e
  cat "$log" >&2
  [ "$rc" -eq "$want" ] || fail "exit $rc (expected $want) from: $*"
}
rm -rf "$work"
mkdir -p "$work"

case $case in
disk_full)
  # Room for the first checkpoints (about 150 kB each at 400 elements) and then no more.
  mkdir "$work/small"
  mount -t tmpfs -o size=520k tmpfs "$work/small"
  expect_exit 1 "$work/full.err" run --out "$work/small/run" --checkpoint-every 200 --keep 100
  grep -q "No space left on device" "$work/full.err" || fail "the message does not give the reason"
  grep -q "checkpoints/[0-9]*\.h5" "$work/full.err" || fail "the message does not name the checkpoint"
  ls "$work/small/run/checkpoints" | grep -q "tmp" && fail "a temporary file is left: $(ls "$work/small/run/checkpoints")"
  newest=$(ls "$work/small/run/checkpoints" | sed 's/\.h5$//' | sort -n | tail -1)
  [ -n "$newest" ] || fail "no checkpoint survived"
  "$bin" inspect "$work/small/run/checkpoints/$newest.h5" > "$work/inspect.out" ||
    fail "the newest checkpoint $newest.h5 is not readable"
  # The run folder moved to a disk with room (its time series continues from the checkpoint),
  # resumed in place, against the same run uninterrupted.
  cp -a "$work/small/run" "$work/resumed"
  umount "$work/small"
  "$bin" resume "$work/resumed/checkpoints/$newest.h5" --out "$work/resumed" --threads 1 --quiet > /dev/null
  run --out "$work/whole" --checkpoint-every 200 --keep 100 > /dev/null
  h5diff --exclude-path /meta "$work/whole/checkpoints/final.h5" "$work/resumed/checkpoints/final.h5" ||
    fail "resumed from $newest.h5: final.h5 differs from the uninterrupted run's"
  echo "disk full: exit 1 with the reason, checkpoint $newest.h5 whole, the resumed run bit-identical" ;;
read_only)
  mkdir "$work/ro"
  mount -t tmpfs -o ro,size=64k tmpfs "$work/ro"
  expect_exit 2 "$work/ro.err" run --out "$work/ro/run"
  grep -q -- "--out" "$work/ro.err" || fail "the message does not name --out"
  grep -q "Read-only file system" "$work/ro.err" || fail "the message does not give the reason"
  umount "$work/ro"
  echo "read-only --out: exit 2 naming --out and the reason" ;;
deleted)
  # A run long enough to be caught: checkpoints every 100 iterations, the folder removed after the first.
  run --out "$work/run" --checkpoint-every 100 --keep 100 > /dev/null 2> "$work/deleted.err" &
  pid=$!
  n=0
  while [ ! -e "$work/run/checkpoints/100.h5" ]; do
    n=$((n + 1))
    [ $n -lt 600 ] || { kill $pid; fail "no checkpoint 100.h5 after 60 s"; }
    kill -0 $pid 2>/dev/null || fail "the run ended before its first checkpoint"
    sleep 0.1
  done
  # Moved away in one rename (an rm -rf races with the run's next checkpoint file appearing in
  # the folder it empties), then removed: the run's next checkpoint finds no folder.
  mv "$work/run/checkpoints" "$work/gone"
  rm -rf "$work/gone" 2>/dev/null || true  # (a checkpoint finished in it meanwhile: harmless)
  set +e
  wait $pid
  rc=$?
  set -e
  cat "$work/deleted.err" >&2
  [ "$rc" -eq 1 ] || fail "exit $rc (expected 1) after the checkpoint folder was removed"
  grep -q "checkpoints/[0-9]*\.h5" "$work/deleted.err" || fail "the message does not name the checkpoint"
  grep -q "No such file or directory" "$work/deleted.err" || fail "the message does not give the reason"
  echo "checkpoint folder removed under the run: exit 1 naming the file and the reason" ;;
*) fail "unknown case" ;;
esac
