#!/usr/bin/env bash
# The LAMMPS bridge end to end (docs/lammps.md): scripts/lammps_compare.sh on a 400-disk
# cell, rotating and non-rotating, then
# - the engines give mu_s within 2 sigma of each other;
# - the CG profiles velocity_x, stress_yx and spin agree within their errors (RMS z over
#   the layer's bins at most 2), and the layer's mean solid fraction within 1 % (its
#   profile carries the layering of each trajectory: docs/lammps.md);
# - export -> import keeps every disk: count, kind, radius and position of the imported
#   run's first snapshot are the data file's;
# - gouge calibrate and compare run on the imported run;
# - a truncated, inconsistent, duplicated or missing dump or series is refused by name
#   (exit 2).
# usage: lammps_test.sh GOUGE SOURCE_DIR   (skipped, exit 77, without lmp)
set -euo pipefail
gouge=$1 source=$2
command -v lmp > /dev/null || { echo "SKIP: no lmp (apt-get install lammps; scripts/setup.sh does)"; exit 77; }
dir=$(mktemp -d)
trap 'rm -rf "$dir"' EXIT
fail() { echo "FAIL: $*"; exit 1; }
bash "$source/scripts/lammps_compare.sh" --no-setup --gouge "$gouge" --output "$dir/c" --disks 400 --length 40 \
  --strain 1.5 --velocity 1e-3 --ranks 1 > "$dir/log" 2>&1 || fail "lammps_compare.sh: $(tail -20 "$dir/log")"
cat "$dir/c/engines.md"
/usr/bin/python3 - "$dir/c/engines.csv" <<'PY' || fail "$(cat "$dir/c/engines.md")"
import csv, sys
bad = []
for r in csv.DictReader(open(sys.argv[1])):
    if r["engine"] != "lammps":
        continue
    case = f"rotation {r['rotation']}"
    if abs(float(r["z"])) > 2:
        bad.append(f"{case}: mu_s {r['mu_s']} differs from Gouge's by {float(r['z']):+.2f} sigma")
    if not abs(float(r["solid_fraction_mean_difference"])) <= 0.01:
        bad.append(f"{case}: the mean solid fraction differs by {r['solid_fraction_mean_difference']}")
    for f in ("velocity_x", "stress_yx", "spin"):
        v = r[f"rms_z_{f}"]
        if v and not float(v) <= 2:
            bad.append(f"{case}: profile {f} RMS z = {v}")
    if r["disks_kept"] != "1" or not float(r["max_position_difference"]) <= 1e-12 or \
            not float(r["max_radius_difference"]) <= 1e-15:
        bad.append(f"{case}: the round trip changed the disks: {r}")
if bad:
    sys.exit("\n".join(bad))
PY

# The exact body drag (docs/lammps.md): one free disk under the deck's two fix langevin at
# T = 0 for gamma = 0.01, damp 4/(3 gamma) with omega and 4/gamma without, for t = 10: its
# velocity must decay as exp(-gamma t) and its spin as exp(-2 gamma t) (torque
# -gamma m R^2 omega on I = m R^2 / 2), each within 1e-3. fix langevin's own torque,
# -(4/3) m R^2 omega / damp, is what makes these the right damps.
mkdir -p "$dir/drag"
cat > "$dir/drag/data.one" <<'DATA'
one disk

1 atoms
1 atom types

0 10 xlo xhi
0 10 ylo yhi
-0.5 0.5 zlo zhi

Atoms # sphere

1 1 1.3 1.0 5.0 5.0 0.0
DATA
cat > "$dir/drag/in.drag" <<'DECK'
units lj
dimension 2
atom_style sphere
atom_modify map array
boundary p p p
comm_modify vel yes
read_data data.one
set group all density/disc 1.0
set atom 1 omega 0 0 1.0
velocity all set 1.0 0 0
pair_style granular
pair_coeff * * hooke 1.0 0.0 tangential linear_history 0.1 0.0 0.5 damping mass_velocity
timestep 0.05
fix integrate all nve/sphere disc
fix drag_spin all langevin 0.0 0.0 133.33333333333334 1 omega yes
fix drag all langevin 0.0 0.0 400 2
fix plane all enforce2d
compute spin all property/atom omegaz
compute spin_sum all reduce sum c_spin
variable spin equal c_spin_sum
variable speed equal vx[1]
thermo_style custom step v_speed v_spin
thermo_modify format float %.12g
thermo 200
run 200
DECK
(cd "$dir/drag" && lmp -in in.drag -log none > out) || fail "the drag deck: $(tail -5 "$dir/drag/out")"
read -r speed spin < <(awk '$1 == 200 { print $2, $3 }' "$dir/drag/out")
awk -v v="$speed" -v w="$spin" 'BEGIN { ev = exp(-0.1); ew = exp(-0.2)
  exit !(v > 0 && w > 0 && (v / ev - 1) ^ 2 < 1e-6 && (w / ew - 1) ^ 2 < 1e-6) }' ||
  fail "body drag: v(10) = $speed (expected $(awk 'BEGIN { print exp(-0.1) }')), omega(10) = $spin (expected $(awk 'BEGIN { print exp(-0.2) }'))"

# calibrate and compare read the imported run unchanged (the fit cut short for time, one
# law: exit 0, or 3 for a fit that did not converge, with its last iterate written).
imported=$dir/c/rotation_true/imported_np1
rc=0
"$gouge" calibrate "$imported/run.h5" "$imported/cg/fields.h5" --profile-points 0 --max-iterations 30 --cells 8 \
  --law constant --most-cells 8 --steps 20 --plate-rotation fixed --output "$dir/cal" > "$dir/cal.log" 2>&1 || rc=$?
[ "$rc" = 0 ] || { [ "$rc" = 3 ] && grep -q "did not converge" "$dir/cal.log"; } ||
  fail "calibrate on the imported run: exit $rc: $(tail -5 "$dir/cal.log")"
[ -f "$dir/cal/calibration.h5" ] && [ -f "$dir/cal/scene_check/fe.h5" ] || fail "calibrate wrote no calibration: $(tail -5 "$dir/cal.log")"
"$gouge" compare "$dir/cal/scene_check/fe.h5" "$imported/cg/fields.h5" --run "$imported/run.h5" --output "$dir/cmp" \
  > "$dir/cmp.log" 2>&1 || fail "compare on the imported run: $(tail -5 "$dir/cmp.log")"
[ -f "$dir/cmp/compare.h5" ] || fail "compare wrote no compare.h5"

# Bad input: each damage in a copy of the rotating deck, refused by name with exit 2.
deck=$dir/c/rotation_true/lammps_np1
refused() {  # refused NAME EXPECTED_TEXT: import of $dir/bad fails with exit 2 and the text
  local out rc=0
  out=$("$gouge" import-lammps "$dir/bad" --output "$dir/bad_run_$1" 2>&1) || rc=$?
  [ "$rc" = 2 ] || fail "$1: exit $rc, expected 2: $out"
  grep -qF -- "$2" <<< "$out" || fail "$1: the message does not say '$2': $out"
  [ ! -e "$dir/bad_run_$1/run.h5" ] || fail "$1: a run.h5 was written"
}
fresh() { rm -rf "$dir/bad"; cp -r "$deck" "$dir/bad"; }
last=$(ls "$deck"/particles.*.dump | sed 's/.*particles\.\([0-9]*\)\.dump/\1/' | sort -n | tail -1)
fresh; head -n -3 "$dir/bad/particles.$last.dump" > "$dir/t" && mv "$dir/t" "$dir/bad/particles.$last.dump"
refused truncated "particles.$last.dump: "
fresh; rm "$dir/bad/contacts.$last.dump"
refused missing "contacts.$last.dump: absent"
fresh; sed -i '4s/.*/9999/' "$dir/bad/particles.0.dump"
refused count "9999"
fresh; head -n -2 "$dir/bad/series_state.txt" > "$dir/t" && mv "$dir/t" "$dir/bad/series_state.txt"
refused series "no row for step"
fresh; sed -i 's/^free_count = .*/free_count = 12/' "$dir/bad/gouge_export.txt"
refused inconsistent "atoms, expected"
fresh; sed -i '10s/^1 1 /1 3 /' "$dir/bad/particles.0.dump"
refused kind "has type 3"
fresh; awk 'NR == 4 { $0 = $0 + 1 } { print } NR == 10 { print }' "$dir/bad/contacts.0.dump" > "$dir/t" &&
  mv "$dir/t" "$dir/bad/contacts.0.dump"
refused duplicate "a second time"
fresh; sed -i '10s/^[0-9]* /1e30 /' "$dir/bad/contacts.0.dump"
refused atom_id "pairs atoms 1e+30"
fresh; sed -i '4s/.*/9000000000000000000/' "$dir/bad/particles.0.dump"
refused huge_count "expected 9000000000000000000 (its header's count)"
echo "lammps bridge: engines agree, round trip kept every disk, calibrate and compare read the import, 9 damaged folders refused"
