#!/usr/bin/env bash
# Issue 28, part 4: does the calibrated bending stiffness B = 2 G l^2 agree with the DEM's
# couple stresses, as rolling resistance gives the disks a moment of their own? For each
# rolling friction mu_r in 0, 0.05, 0.2, 1: a DEM run of the quick scene (400 disks,
# L = 40, strain 2, elastic probe), its fields over the second half of the shear, and a
# calibration; then the table of l, B and the DEM's and the calibrated column's
# couple-stress/curvature lines (scripts/bending_table.py).
#
# usage: bash scripts/bending_study.sh [--output DIR] [--disks N] [--length L] [--strain G]
#                                      [--rolling "0 0.05 0.2 1"] [--gouge BINARY] [--no-setup]
# Resumable: finished runs, fields and calibrations are kept and skipped.
set -euo pipefail
cd "$(dirname "$0")/.."
out=output/bending disks=400 length=40 strain=2 rolling="0 0.05 0.2 1" gouge=build/apps/gouge setup=1
while [ $# -gt 0 ]; do
  case "$1" in
    --output) out=$2; shift ;;
    --disks) disks=$2; shift ;;
    --length) length=$2; shift ;;
    --strain) strain=$2; shift ;;
    --rolling) rolling=$2; shift ;;
    --gouge) gouge=$2; shift ;;
    --no-setup) setup=0 ;;
    *) echo "bending_study.sh: unknown argument '$1' (see the usage at the top of the script)" >&2; exit 2 ;;
  esac
  shift
done
source scripts/study_lib.sh
study_setup "$setup"
mkdir -p "$out"
start=$(date +%s)
half=$(/usr/bin/python3 -c "print($strain / 2)")
for mur in $rolling; do
  run="$out/mu_r_$mur"
  dem_run "$run" examples/shear_cell_quick.prm --set "Cell/Number of disks=$disks" --set "Cell/Cell length=$length" \
    --set "Protocol/Shear strain=$strain" --set 'Protocol/Elastic probe=true' --set 'Output/VTK=false' \
    --set "Material/Rolling friction=$mur"
  [ -f "$run/cg/fields.h5" ] || "$gouge" cg "$run/run.h5" --strain-window "$half:1e9" --no-vtk --output "$run/cg" --quiet
  if [ ! -f "$run/calibration/calibration.h5" ]; then
    echo "bending_study: calibration mu_r = $mur (log $run/calibration.log)"
    code=0
    "$gouge" calibrate "$run/run.h5" "$run/cg/fields.h5" --output "$run/calibration" > "$run/calibration.log" || code=$?
    [ "$code" -eq 0 ] || [ "$code" -eq 3 ] || exit "$code"
  fi
done
/usr/bin/python3 scripts/bending_table.py "$out" $rolling
echo "bending_study: $(( $(date +%s) - start )) s"
