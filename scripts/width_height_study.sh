#!/usr/bin/env bash
# Issue 28, part 4: do shear bands scale with the layer height H, or stay at a few l?
# Dense packings (frictionless preparation, which localise in the DEM) of 200, 400 and 800
# disks on L = 40 (three heights), three seeds each, sheared to strain 2 with the elastic
# probe; the fields over the second half; one calibration (400 disks, seed 1) predicting
# every cell at its own gap (scripts/transfer_table.py scene); gouge compare gives the
# DEM's and the FE's band widths (compare.h5 /band_widths). Table: scripts/width_height_table.py.
#
# usage: bash scripts/width_height_study.sh [--output DIR] [--disks "200 400 800"] [--seeds "1 2 3"]
#                                           [--strain G] [--gouge BINARY] [--no-setup]
# Resumable: what is finished is kept and skipped.
set -euo pipefail
cd "$(dirname "$0")/.."
out=output/width_height disks_list="200 400 800" seeds="1 2 3" strain=2 length=40 gouge=build/apps/gouge setup=1
while [ $# -gt 0 ]; do
  case "$1" in
    --output) out=$2; shift ;;
    --disks) disks_list=$2; shift ;;
    --seeds) seeds=$2; shift ;;
    --strain) strain=$2; shift ;;
    --gouge) gouge=$2; shift ;;
    --no-setup) setup=0 ;;
    *) echo "width_height_study.sh: unknown argument '$1' (see the usage at the top of the script)" >&2; exit 2 ;;
  esac
  shift
done
source scripts/study_lib.sh
study_setup "$setup"
mkdir -p "$out"
start=$(date +%s)
half=$(/usr/bin/python3 -c "print($strain / 2)")
for disks in $disks_list; do
  for seed in $seeds; do
    run="$out/n${disks}_s${seed}"
    dem_run "$run" examples/shear_cell_quick.prm --set "Cell/Number of disks=$disks" \
      --set "Cell/Cell length=$length" --set "Cell/Seed=$seed" --set "Protocol/Shear strain=$strain" \
      --set 'Protocol/Elastic probe=true' --set 'Protocol/Preparation friction=0' \
      --set 'Protocol/Relaxation maximum time=200000' --set 'Output/Snapshots per unit strain=40' \
      --set 'Output/VTK=false'
    [ -f "$run/cg/fields.h5" ] || "$gouge" cg "$run/run.h5" --strain-window "$half:1e9" --no-vtk --output "$run/cg" --quiet
  done
done
reference="$out/n400_s1"
if [ ! -f "$reference/calibration/calibration.h5" ]; then
  echo "width_height_study: calibration of $reference"
  code=0
  "$gouge" calibrate "$reference/run.h5" "$reference/cg/fields.h5" --output "$reference/calibration" \
    > "$reference/calibration.log" || code=$?
  [ "$code" -eq 0 ] || [ "$code" -eq 3 ] || exit "$code"
fi
for disks in $disks_list; do
  for seed in $seeds; do
    run="$out/n${disks}_s${seed}"
    if [ ! -f "$run/fe/fe.h5" ]; then
      # 2 % past the DEM's last snapshot: gouge compare needs the FE run to cover the window.
      /usr/bin/python3 scripts/transfer_table.py scene "$reference/calibration" "$run/run.h5" --strain-margin 1.02 \
        > "$run/predicted.prm"
      "$gouge" fe "$run/predicted.prm" --output "$run/fe" > "$run/fe.log" || true
    fi
    cross=(--cross-cell)
    [ "$run" = "$reference" ] && cross=()
    if [ -f "$run/fe/fe.h5" ] && [ ! -f "$run/compare/compare.h5" ]; then
      "$gouge" compare "$run/fe/fe.h5" "$run/cg/fields.h5" --output "$run/compare" --quiet "${cross[@]}" \
        > "$run/compare.log" 2>&1 || echo "width_height_study: $run: no comparison (see $run/compare.log)"
    fi
  done
done
/usr/bin/python3 scripts/width_height_table.py "$out" --disks $disks_list --seeds $seeds
echo "width_height_study: $(( $(date +%s) - start )) s"
