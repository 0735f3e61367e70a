#!/usr/bin/env bash
# Files and processes (docs/stability.md, "Files and processes"), end to end with real
# processes and real I/O failures.
# usage: reliability_test.sh GOUGE SOURCE_DIR writes|disk-full|processes
#   writes     every write of run.h5 and checkpoint.h5 fails at a file-size limit
#              (ulimit -f): exit 1 naming the file and the reason, the previous files
#              untouched, and --resume continues from them
#   disk-full  the same on a full tmpfs (needs mount; exit 77, skipped, where it is not
#              permitted)
#   fe-input   gouge fe refuses a self-include, include /dev/zero, an empty scene and a
#              subnormal angle with exit 2 naming them (built with the FE model only)
#   processes  one writer per output folder (a second gouge dem or gouge sweep exits 2
#              naming the holder's pid); a sweep's runs end with it, whether it is killed
#              (SIGKILL) or asked to stop (SIGTERM, forwarded)
set -uo pipefail
gouge=$1 source=$2 mode=$3
dir=$(mktemp -d)
mounted=""
cleanup() {
  [ -n "$mounted" ] && umount "$mounted" 2>/dev/null
  for pid in $(jobs -p); do kill -KILL "$pid" 2>/dev/null; done
  rm -rf "$dir"
}
trap cleanup EXIT
fail() { echo "FAIL: $*"; exit 1; }
cat > "$dir/tiny.prm" <<PRM
subsection Cell
  set Number of disks = 150
  set Cell length = 24
end
subsection Protocol
  set Compression time = 300
  set Relaxation maximum time = 1500
  set Shear strain = 0.05
end
subsection Output
  set Progress interval = 0
  set VTK = false
end
PRM
sed 's/set Shear strain = 0.05/set Shear strain = 50/' "$dir/tiny.prm" > "$dir/long.prm"

# A run stopped after some steps, its files kept aside; then one more save that must
# fail; the files must be the same bytes and resumable.
good_run() {  # OUT
  if [ ! -f "$dir/good/checkpoint.h5" ]; then
    "$gouge" dem "$dir/tiny.prm" --output "$dir/good" --stop-after-steps 200 > /dev/null || fail "the first run failed"
    cp "$dir/good/run.h5" "$dir/run.h5.good" && cp "$dir/good/checkpoint.h5" "$dir/checkpoint.h5.good" ||
      fail "cannot keep the first run's files aside"
  fi
  mkdir -p "$1" && cp "$dir/good/run.h5" "$dir/good/checkpoint.h5" "$dir/good/used_parameters.prm" "$1/" ||
    fail "cannot copy the first run's files to $1"
}
files_intact() {  # OUT WHAT
  cmp -s "$1/run.h5" "$dir/run.h5.good" || fail "$2: run.h5 changed"
  cmp -s "$1/checkpoint.h5" "$dir/checkpoint.h5.good" || fail "$2: checkpoint.h5 changed"
  ls "$1"/*.partial > /dev/null 2>&1 && fail "$2: a .partial file was left"
  return 0
}
resumes() {  # OUT WHAT
  "$gouge" dem "$dir/tiny.prm" --output "$1" --resume --stop-after-steps 100 > "$dir/resume.out" 2>&1 ||
    fail "$2: --resume from the kept files failed: $(cat "$dir/resume.out")"
  grep -q "resuming .* at step 200" "$dir/resume.out" || fail "$2: did not resume at step 200: $(cat "$dir/resume.out")"
}

case "$mode" in
writes)
  # run.h5 is about 30 KiB, checkpoint.h5 about 60 (used_parameters.prm, 13 KiB, fits
  # all): limits below the first and between the two fail the first file's write or the
  # second's after the first succeeded.
  for limit in 16 40 56; do
    out="$dir/limit_$limit"
    good_run "$out"
    rc=0
    (ulimit -f "$limit"; exec "$gouge" dem "$dir/tiny.prm" --output "$out" --resume --stop-after-steps 100) \
      > "$dir/out" 2> "$dir/err" || rc=$?
    if [ "$rc" = 0 ]; then
      # Both files fitted (the run's files grow by little): nothing to check at this limit.
      continue
    fi
    [ "$rc" = 1 ] || fail "limit $limit KiB: exit $rc, not 1: $(cat "$dir/err")"
    grep -q "cannot write $out/\(run\|checkpoint\).h5 (the previous file is kept)" "$dir/err" ||
      fail "limit $limit KiB: the message does not name the file: $(cat "$dir/err")"
    grep -q "File too large" "$dir/err" || fail "limit $limit KiB: the message does not give the reason: $(cat "$dir/err")"
    grep -qi "HDF5-DIAG\|sanitizer\|#0 " "$dir/err" && fail "limit $limit KiB: more than one message: $(cat "$dir/err")"
    # run.h5 is written first: when the checkpoint failed, run.h5 holds the new state,
    # readable; the checkpoint is the old one.
    if grep -q "cannot write $out/checkpoint.h5" "$dir/err"; then
      cmp -s "$out/checkpoint.h5" "$dir/checkpoint.h5.good" || fail "limit $limit KiB: checkpoint.h5 changed"
    else
      files_intact "$out" "limit $limit KiB"
    fi
    resumes "$out" "limit $limit KiB"
    failures=$((${failures:-0} + 1))
  done
  [ "${failures:-0}" -ge 2 ] || fail "only ${failures:-0} limits made a write fail"
  ;;
disk-full)
  mnt="$dir/full"
  mkdir -p "$mnt"
  if ! mount -t tmpfs -o size=512k tmpfs "$mnt" 2> /dev/null; then
    echo "SKIP: cannot mount a tmpfs here"
    exit 77
  fi
  mounted="$mnt"
  out="$mnt/run"
  good_run "$out"
  # Fill the disk to 20 KiB: used_parameters.prm (13 KiB) fits, run.h5 (30 KiB) not.
  rm -f "$mnt/filler" && free_kib=$(df -k --output=avail "$mnt" | tail -1)
  dd if=/dev/zero of="$mnt/filler" bs=1k count=$((free_kib - 20)) 2> /dev/null ||
    fail "disk full: cannot fill $mnt to 20 KiB free ($free_kib KiB free)"
  rc=0
  "$gouge" dem "$dir/tiny.prm" --output "$out" --resume --stop-after-steps 100 > "$dir/out" 2> "$dir/err" || rc=$?
  [ "$rc" = 1 ] || fail "disk full: exit $rc, not 1: $(cat "$dir/err")"
  grep -q "cannot write $out/run.h5 (the previous file is kept): not enough free space" "$dir/err" ||
    fail "disk full: the message: $(cat "$dir/err")"
  files_intact "$out" "disk full"
  # (A write that fails after the free-space check passed, ENOSPC from write(2), is the
  # 'writes' mode's EFBIG: on tmpfs the check is exact.)
  rm -f "$mnt/filler"
  resumes "$out" "disk full"
  ;;
processes)
  wait_for_pid() {  # FILE: the pid in a lock file, once written
    for _ in $(seq 1 300); do
      [ -s "$1" ] && { cat "$1"; return 0; }
      sleep 0.1
    done
    fail "no pid in $1"
  }
  # wait_for_pid runs in $(...): its fail ends only that subshell, so each use is
  # followed by `|| { echo "$var"; exit 1; }` (the FAIL line it printed) and this check.
  numeric_pid() {  # PID WHAT
    case $1 in ''|*[!0-9]*) fail "no $2 pid: $1" ;; esac
  }
  # Two gouge dem into one folder: the second exits 2 naming the first, fresh or --resume.
  "$gouge" dem "$dir/long.prm" --output "$dir/one" > /dev/null 2>&1 &
  first=$!
  holder=$(wait_for_pid "$dir/one/gouge.lock") || { echo "$holder"; exit 1; }
  numeric_pid "$holder" "holder"
  [ "$holder" = "$first" ] || fail "the lock file names $holder, not $first"
  for extra in "" "--resume"; do
    rc=0
    "$gouge" dem "$dir/long.prm" --output "$dir/one" $extra > /dev/null 2> "$dir/err" || rc=$?
    [ "$rc" = 2 ] || fail "a second gouge dem $extra into a locked folder: exit $rc, not 2"
    grep -q "in use by another gouge process (pid $first" "$dir/err" || fail "the refusal: $(cat "$dir/err")"
  done
  kill -KILL "$first"; wait "$first" 2> /dev/null
  # The kernel released the dead run's lock.
  "$gouge" dem "$dir/long.prm" --output "$dir/one" --resume --stop-after-steps 10 > /dev/null 2> "$dir/err" ||
    fail "the folder of a killed run stayed locked: $(cat "$dir/err")"

  cat > "$dir/one_run.prm" <<PRM
subsection Sweep
  set Scene = long.prm
  set Jobs = 1
  set Parameter 1 = Material/Friction coefficient
  set Values 1 = 0.5
end
PRM
  # A sweep killed outright takes its run with it.
  "$gouge" sweep "$dir/one_run.prm" --output "$dir/sweep" > /dev/null 2>&1 &
  sweep=$!
  child=$(wait_for_pid "$dir/sweep/run_0000/gouge.lock") || { echo "$child"; exit 1; }
  numeric_pid "$child" "child"
  sweep_holder=$(wait_for_pid "$dir/sweep/gouge.lock") || { echo "$sweep_holder"; exit 1; }
  numeric_pid "$sweep_holder" "sweep"
  [ "$sweep_holder" = "$sweep" ] || fail "the sweep's lock does not name it"
  rc=0
  "$gouge" sweep "$dir/one_run.prm" --output "$dir/sweep" > /dev/null 2> "$dir/err" || rc=$?
  [ "$rc" = 2 ] || fail "a second gouge sweep into a locked folder: exit $rc, not 2"
  grep -q "in use by another gouge process (pid $sweep" "$dir/err" || fail "the sweep's refusal: $(cat "$dir/err")"
  kill -KILL "$sweep"; wait "$sweep" 2> /dev/null
  for _ in $(seq 1 100); do kill -0 "$child" 2> /dev/null || break; sleep 0.1; done
  kill -0 "$child" 2> /dev/null && fail "the run $child outlived its killed sweep"

  # A sweep asked to stop forwards the signal, waits for its run, and ends by it.
  rm -f "$dir/sweep/run_0000/gouge.lock"
  "$gouge" sweep "$dir/one_run.prm" --output "$dir/sweep" > "$dir/sweep.out" 2>&1 &
  sweep=$!
  child=$(wait_for_pid "$dir/sweep/run_0000/gouge.lock") || { echo "$child"; exit 1; }
  numeric_pid "$child" "child"
  kill -TERM "$sweep"
  rc=0
  wait "$sweep" || rc=$?
  [ "$rc" = 143 ] || fail "the stopped sweep: exit $rc, not 143 (SIGTERM): $(cat "$dir/sweep.out")"
  kill -0 "$child" 2> /dev/null && fail "the run $child outlived its stopped sweep"
  grep -q "stopping 1 run" "$dir/sweep.out" || fail "the sweep did not say it stopped its run: $(cat "$dir/sweep.out")"
  ;;
fe-input)
  fe_refuses() {  # EXPECTED SCENE [--set ...]
    local expected=$1 scene=$2
    shift 2
    rc=0
    "$gouge" fe "$scene" --output "$dir/fe" "$@" > /dev/null 2> "$dir/err" || rc=$?
    [ "$rc" = 2 ] || fail "gouge fe $scene $*: exit $rc, not 2: $(cat "$dir/err")"
    grep -qF "$expected" "$dir/err" || fail "gouge fe $scene $*: the message: $(cat "$dir/err")"
  }
  echo "include $dir/self.prm" > "$dir/self.prm"
  echo "include /dev/zero" > "$dir/zero.prm"
  : > "$dir/empty.prm"
  printf 'subsection Plasticity\n  set Dilatancy angle = 1e-320\nend\n' > "$dir/angle.prm"
  fe_refuses "the file includes itself" "$dir/self.prm"
  fe_refuses "/dev/zero is not a regular file" "$dir/zero.prm"
  fe_refuses "sets nothing" "$dir/empty.prm"
  fe_refuses "parameter 'Plasticity/Dilatancy angle' = 1e-320: a double cannot hold it" "$dir/angle.prm"
  fe_refuses "parameter 'Plasticity/Dilatancy angle' = 1e-320" "$source/examples/shear_layer_fe_small.prm" \
    --set "Plasticity/Dilatancy angle=1e-320"
  fe_refuses "contains a line break" "$source/examples/shear_layer_fe_small.prm" \
    --set "$(printf 'Plasticity/Dilatancy angle=1\nset Cohesion = 2')"
  ;;
*) fail "unknown mode $mode" ;;
esac
echo "1 passed, 0 failed"
