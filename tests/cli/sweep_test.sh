#!/usr/bin/env bash
# gouge sweep: a 2 × 2 study of tiny runs finishes, writes one summary row per run,
# skips finished runs when started again, and spreads the runs over MPI ranks.
# usage: sweep_test.sh GOUGE SOURCE_DIR [mpi]
set -euo pipefail
gouge=$1 source=$2 mode=${3:-serial}
dir=$(mktemp -d)
trap 'rm -rf "$dir"' EXIT
cp "$source/examples/shear_cell_quick.prm" "$dir/scene.prm"
cp "$source/examples/shear_cell_quick.prm" "$dir/shear_cell_quick.prm"
cat > "$dir/tiny.prm" <<PRM
subsection Sweep
  set Scene = scene.prm
  set Jobs = 2
  set Common overrides = Cell/Number of disks=150; Cell/Cell length=24; Protocol/Compression time=300; Protocol/Relaxation maximum time=1500; Protocol/Shear strain=0.05; Output/Progress interval=0
  set Parameter 1 = Material/Friction coefficient
  set Values 1 = 0.2, 0.8
  set Parameter 2 = Material/Rotation
  set Values 2 = true, false
end
PRM
fail() { echo "FAIL: $*"; exit 1; }
if [ "$mode" = mpi ]; then
  export OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1
  out=$(mpirun -np 2 --oversubscribe "$gouge" sweep "$dir/tiny.prm" --jobs 1)
  echo "$out" | grep -q "2 here (rank 0 of 2)" || fail "rank 0 did not take half the runs: $out"
  echo "$out" | grep -q "2 here (rank 1 of 2)" || fail "rank 1 did not take half the runs: $out"
else
  "$gouge" sweep "$dir/tiny.prm"
fi
summary="$dir/tiny/summary.csv"
[ -f "$summary" ] || fail "no summary.csv"
[ "$(grep -c '^run_' "$summary")" = 4 ] || fail "expected 4 runs in $(cat "$summary")"
[ "$(grep -c '"finished"' "$summary")" = 4 ] || fail "not all runs finished: $(cat "$summary")"
head -1 "$summary" | grep -q 'mu_s,mu_s_err,mu_h,mu_h_err' || fail "missing columns"
grep -q '^run_0003,0.8,false,"finished",[0-9.e-]*,' "$summary" || fail "run_0003 row: $(cat "$summary")"
[ -f "$dir/tiny/summary.h5" ] || fail "no summary.h5"
again=$("$gouge" sweep "$dir/tiny.prm")
[ "$(echo "$again" | grep -c 'already finished')" = 4 ] || fail "finished runs were not skipped: $again"
# Linked entries vary together, and --set 'Sweep/...' replaces the file's entries while
# any other --set reaches every run: two runs, (0.2, 3) and (0.8, 4) for seed and mu.
"$gouge" sweep "$dir/tiny.prm" --output "$dir/linked" \
  --set 'Sweep/Parameter 1=Material/Friction coefficient | Cell/Seed' --set 'Sweep/Values 1=0.2 | 3, 0.8 | 4' \
  --set 'Sweep/Values 2=true' --set 'Protocol/Shear strain=0.06' > /dev/null
linked="$dir/linked/summary.csv"
[ "$(grep -c '^run_' "$linked")" = 2 ] || fail "linked axis: $(cat "$linked")"
head -1 "$linked" | grep -q '^run,"Material/Friction coefficient","Cell/Seed","Material/Rotation",status' || fail "linked columns: $(head -1 "$linked")"
grep -q '^run_0001,0.8,4,true,"finished"' "$linked" || fail "linked run_0001: $(cat "$linked")"
grep -q 'Shear strain *= 0.06' "$dir/linked/run_0001/used_parameters.prm" || fail "--set did not reach the run"
grep -q 'Seed *= 4' "$dir/linked/run_0001/used_parameters.prm" || fail "the linked seed did not reach the run"
sed 's/Values 1 = 0.2, 0.8/Values 1 = 0.2 | 1, 0.8/; s/Parameter 1 = Material\/Friction coefficient/Parameter 1 = Material\/Friction coefficient | Cell\/Seed/' "$dir/tiny.prm" > "$dir/bad_tuple.prm"
if "$gouge" sweep "$dir/bad_tuple.prm" 2> "$dir/err"; then fail "a tuple of the wrong length was accepted"; fi
grep -q "links 2 entries, but the value '0.8'" "$dir/err" || fail "tuple error: $(cat "$dir/err")"
# A bad value stops the whole sweep before any run starts.
sed -i 's/Values 1 = 0.2, 0.8/Values 1 = 0.2, -1/' "$dir/tiny.prm"
rm -rf "$dir/tiny"
if "$gouge" sweep "$dir/tiny.prm" 2> "$dir/err"; then fail "a negative friction was accepted"; fi
grep -q "Friction coefficient" "$dir/err" || fail "the error does not name the parameter: $(cat "$dir/err")"
[ ! -d "$dir/tiny/run_0000" ] || fail "a run started despite the bad value"
# A sweep too large to build (3000 x 3000 values built 9 million combinations before
# validating any): refused at once, naming the axes' sizes, with nothing started.
values=$(seq -s, 1 3000)
if timeout 60 "$gouge" sweep "$dir/tiny.prm" --output "$dir/huge" --set "Sweep/Values 1=$values" \
    --set "Sweep/Parameter 2=Cell/Seed" --set "Sweep/Values 2=$values" 2> "$dir/err"; then
  fail "a sweep of 9 million runs was accepted"
fi
grep -q "(3000 x 3000) make 9e+06 runs, more than the 100000 one sweep takes" "$dir/err" || fail "huge sweep: $(cat "$dir/err")"
[ ! -d "$dir/huge/run_0000" ] || fail "a run of the huge sweep started"
# The example sweep itself, cut down to two tiny runs.
sed -e 's/^  set Values 1 = .*/  set Values 1 = 0.5/' -e 's/^  set Values 3 = .*/  set Values 3 = 1/' \
    -e 's/^  set Common overrides = \(.*\)/  set Common overrides = \1; Cell\/Number of disks=150; Cell\/Cell length=24; Protocol\/Compression time=300; Protocol\/Relaxation maximum time=1500; Protocol\/Shear strain=0.05/' \
    "$source/examples/sweep_friction.prm" > "$dir/sweep_friction.prm"
"$gouge" sweep "$dir/sweep_friction.prm" > /dev/null
[ "$(grep -c '"finished"' "$dir/sweep_friction/summary.csv")" = 2 ] || fail "example sweep: $(cat "$dir/sweep_friction/summary.csv")"
echo "1 passed, 0 failed"
