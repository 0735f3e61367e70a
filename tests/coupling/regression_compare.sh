#!/bin/bash
# gouge compare end to end on small real runs: a 400-disk DEM run (shear strain 0.4,
# 100 snapshots per unit strain), its fields over 0.1..0.4, an FE run of the same cell
# (4 x 28 Q2 cells, 40 load steps to a shear strain of 0.5); then compare, and the same
# fields against an FE run of another cell (refused: exit 2, nothing written).
# usage: regression_compare.sh GOUGE SOURCE_DIR
set -euo pipefail
gouge=$1
source_dir=$2
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
cd "$work"

"$gouge" dem "$source_dir/examples/shear_cell_quick.prm" --output dem --set "Cell/Number of disks=400" \
  --set "Cell/Cell length=40" --set "Protocol/Shear strain=0.4" --set "Output/Snapshots per unit strain=100" \
  --set "Output/VTK=false" > dem.log
"$gouge" cg dem/run.h5 --strain-window 0.1:0.4 --no-vtk --quiet

fe_scene() {  # LENGTH HEIGHT
  cat <<PRM
subsection Geometry
  set Length = $1
  set Height = $2
  set Cells x = 4
  set Cells y = 28
end
subsection Material
  set Shear modulus = 0.1
  set Poisson ratio = 0.4
  set Coupling modulus = 0.2
  set Internal length = 2
end
subsection Plasticity
  set Enabled = true
  set Friction angle = 17
  set Residual friction angle = 15.4
  set Friction hardening modulus = -20
end
subsection Loading
  set Normal pressure = 0.001
  set Final top displacement = 23
  set Load steps = 40
end
subsection Output
  set VTU interval = 0
end
PRM
}
fe_scene 40 46 > fe.prm
fe_scene 80 46 > fe_other.prm
"$gouge" fe fe.prm --output fe > fe.log
"$gouge" fe fe_other.prm --output fe_other > fe_other.log

"$gouge" compare fe/fe.h5 dem/cg/fields.h5 --output cmp --replicates 50 > compare.log
for f in compare.h5 compare.md compare.csv; do
  test -s "cmp/$f" || { echo "missing cmp/$f"; exit 1; }
done
# Every band width of both is a number; the stresses agree within a few sigma (the FE's
# friction angle was chosen for the DEM's mu*).
grep -q "^band_width,erf_fit,[0-9]" cmp/compare.csv || { cat cmp/compare.csv; exit 1; }
awk -F, '$1 == "discrepancy_rms_z" && $2 == "stress_yy" { if (!($6 + 0 < 10)) { print "stress_yy RMS z " $6; exit 1 } }' \
  cmp/compare.csv

set +e
"$gouge" compare fe_other/fe.h5 dem/cg/fields.h5 --output cmp_other > other.log 2>&1
code=$?
set -e
if [ "$code" != 2 ]; then echo "another cell: exit $code, expected 2"; cat other.log; exit 1; fi
grep -q "different cells" other.log || { cat other.log; exit 1; }
if [ -e cmp_other ]; then echo "another cell: output written"; exit 1; fi
# Inputs of different runs (docs/data-format.md, "Run identity"): an FE scene calibrated
# from another run is refused unless --cross-cell says it is meant; fields whose run is
# not RUN.h5 always; an unreadable input names its role. Each: exit 2, nothing written.
refused() {  # NAME EXPECTED_TEXT ARGS...
  local name=$1 text=$2
  shift 2
  set +e
  "$gouge" compare "$@" --output "cmp_$name" > "$name.log" 2>&1
  local code=$?
  set -e
  if [ "$code" != 2 ]; then echo "$name: exit $code, expected 2"; cat "$name.log"; exit 1; fi
  grep -qF -- "$text" "$name.log" || { echo "$name: no '$text' in:"; cat "$name.log"; exit 1; }
  if [ -e "cmp_$name" ]; then echo "$name: output written"; exit 1; fi
}
"$gouge" fe fe.prm --output fe_foreign --set "Output/Source run id=0123456789abcdef0123456789abcdef" > fe_foreign.log
refused foreign_fe "--cross-cell" fe_foreign/fe.h5 dem/cg/fields.h5
"$gouge" compare fe_foreign/fe.h5 dem/cg/fields.h5 --cross-cell --output cmp_cross --replicates 20 --quiet
/usr/bin/python3 - <<'PY'
import sys, h5py
a = h5py.File("cmp_cross/compare.h5", "r").attrs
text = lambda v: v.decode() if isinstance(v, bytes) else str(v)
if not (int(a["cross_cell"]) == 1 and text(a["fe_run_id"]) == "0123456789abcdef0123456789abcdef"):
    sys.exit("cross-cell comparison not recorded: cross_cell %s, fe_run_id %s" % (a["cross_cell"], text(a["fe_run_id"])))
PY
"$gouge" dem "$source_dir/examples/shear_cell_quick.prm" --output dem2 --set "Cell/Number of disks=100" \
  --set "Cell/Cell length=20" --set "Protocol/Shear strain=0.05" --set "Output/VTK=false" > dem2.log
refused other_run "different runs" fe/fe.h5 dem/cg/fields.h5 --run dem2/run.h5
echo "not an HDF5 file" > garbage.h5
refused garbage_fields "FIELDS.h5 garbage.h5" fe/fe.h5 garbage.h5
refused garbage_fe "FE.h5 garbage.h5" garbage.h5 dem/cg/fields.h5
echo "regression_compare: ok"
