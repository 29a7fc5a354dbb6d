#!/bin/sh
# ctest faults.*: injected file-system faults on `thermodem run` (docs/reliability.md).
#   disk_full   the run's folder on a tmpfs too small for the run: the checkpoint write that
#               meets the full disk fails with exit 1 and the system's reason, no crash, no
#               temporary file left; the newest checkpoint before it is whole (inspect reads
#               it) and `resume` from it, on a disk with room, ends with the bits of an
#               uninterrupted run (h5diff of final.h5 outside /meta)
#   fsync_failed  the disk reports a write error (EIO) at the fsync of the fourth checkpoint
#               (tests/faults/fail_fsync.c, LD_PRELOAD): exit 1 naming the checkpoint, the fsync
#               and the reason, no temporary file left, and the rest as for disk_full; then the
#               same at the fsync of the checkpoints/ folder after a rename: exit 1, the
#               checkpoint in place and whole
#   read_only   --out on a read-only file system: exit 2 naming --out and the reason, before
#               anything runs
#   deleted     the checkpoints/ folder removed under a running run: the next checkpoint write
#               fails with exit 1 naming the file and the reason
# The file systems of disk_full and read_only are tmpfs mounts in a private mount namespace
# (unshare -m as root, else unshare -rm as a user); where neither is allowed they are skipped
# (exit 77).
# Usage: fault_injection_test.sh THERMODEM SOURCE_DIR WORK_DIR disk_full|read_only|deleted
#        fault_injection_test.sh THERMODEM SOURCE_DIR WORK_DIR fsync_failed FAIL_FSYNC_LIBRARY
set -eu
bin=$1 src=$2 work=$3 case=$4
fail() { echo "FAIL ($case): $*" >&2; exit 1; }
if [ -z "${THERMODEM_FAULT_NS:-}" ] && { [ "$case" = disk_full ] || [ "$case" = read_only ]; }; then
  if [ "$(id -u)" = 0 ]; then ns="-m"; else ns="-rm"; fi
  if ! unshare $ns true 2>/dev/null; then echo "SKIP: unshare $ns is not allowed here"; exit 77; fi
  THERMODEM_FAULT_NS=1 exec unshare $ns --propagation private sh "$0" "$@"
fi
scenario="$src/scenarios/default.yaml"
# run ARGS: the default scenario at 400 elements, without its ParaView snapshots (the faults are
# the checkpoints'); under RUN_ENV (NAME=VALUE words) when set.
run() {
  ${RUN_ENV:+env $RUN_ENV} "$bin" run "$scenario" --set sample.build.elements=400 \
    --set output.snapshots_every_iterations=0 --threads 1 --quiet "$@"
}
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
# no_temporary_left RUN: no temporary file of an atomic write is left in RUN/checkpoints.
no_temporary_left() {
  ls "$1/checkpoints" | grep -q "tmp" && fail "a temporary file is left: $(ls "$1/checkpoints")"
  return 0
}
# resumes_bit_identical RUN: the newest checkpoint RUN left is whole (inspect reads it), and the
# run folder, copied to a disk with room (its time series continues from the checkpoint) and
# resumed in place from it, ends with the bits of the same run uninterrupted (final.h5 outside
# /meta).
resumes_bit_identical() {
  newest=$(ls "$1/checkpoints" | sed 's/\.h5$//' | sort -n | tail -1)
  [ -n "$newest" ] || fail "no checkpoint survived"
  "$bin" inspect "$1/checkpoints/$newest.h5" > "$work/inspect.out" ||
    fail "the newest checkpoint $newest.h5 is not readable"
  cp -a "$1" "$work/resumed"
  "$bin" resume "$work/resumed/checkpoints/$newest.h5" --out "$work/resumed" --threads 1 --quiet > /dev/null
  run --out "$work/whole" --checkpoint-every 200 --keep 100 > /dev/null
  h5diff --exclude-path /meta "$work/whole/checkpoints/final.h5" "$work/resumed/checkpoints/final.h5" ||
    fail "resumed from $newest.h5: final.h5 differs from the uninterrupted run's"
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
  no_temporary_left "$work/small/run"
  resumes_bit_identical "$work/small/run"
  umount "$work/small"
  echo "disk full: exit 1 with the reason, checkpoint $newest.h5 whole, the resumed run bit-identical" ;;
fsync_failed)
  preload=$5
  [ -f "$preload" ] || fail "no $preload: build the fail_fsync target (it is built with thermodem_tests)"
  # The fourth checkpoint file's fsync (600.h5, before its rename): 0, 200 and 400 stay, 600
  # never appears under its name.
  RUN_ENV="THERMODEM_FAIL_FSYNC=.h5.tmp- THERMODEM_FAIL_FSYNC_AFTER=3 LD_PRELOAD=$preload"
  expect_exit 1 "$work/fsync.err" run --out "$work/run" --checkpoint-every 200 --keep 100
  RUN_ENV=""
  grep -q "checkpoints/600\.h5: cannot write: fsync of .*600\.h5\.tmp-[0-9]* failed: Input/output error" \
    "$work/fsync.err" || fail "the message does not name the checkpoint, the fsync and the reason"
  no_temporary_left "$work/run"
  [ "$(ls "$work/run/checkpoints")" = "$(printf '0.h5\n200.h5\n400.h5')" ] ||
    fail "expected checkpoints 0, 200 and 400 only: $(ls "$work/run/checkpoints")"
  resumes_bit_identical "$work/run"
  # The folder's fsync after the second checkpoint's rename: that checkpoint is in place and
  # whole, the run stops (it cannot say the rename will survive a power cut).
  RUN_ENV="THERMODEM_FAIL_FSYNC=/run2/checkpoints\$ THERMODEM_FAIL_FSYNC_AFTER=1 LD_PRELOAD=$preload"
  expect_exit 1 "$work/folder.err" run --out "$work/run2" --checkpoint-every 200 --keep 100
  RUN_ENV=""
  grep -q "checkpoints/200\.h5: cannot write: fsync of the folder .*run2/checkpoints .*failed: Input/output error" \
    "$work/folder.err" || fail "the message does not name the folder, the fsync and the reason"
  "$bin" inspect "$work/run2/checkpoints/200.h5" > /dev/null || fail "checkpoint 200.h5 is not whole"
  echo "fsync failed: exit 1 naming the file and the reason, no temporary file, the resumed run bit-identical" ;;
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
