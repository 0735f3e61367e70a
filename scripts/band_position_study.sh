#!/usr/bin/env bash
# Issue 28, part 2: does the packing's own initial state put the FE band where the DEM's is?
# Dense packings (frictionless preparation) of 400 disks (L = 40) and 1600 disks (L = 80),
# seeds 1-3, sheared to strain 2 with the elastic probe. For each cell: fields around the
# peak of mu* (scripts/transfer_table.py peak-window) and over gamma >= 1; `gouge calibrate`
# on both windows (every law, the lowest AIC kept; the initial void-ratio profile of the
# packing, coupling/initial_state.hpp); its scene check's fe.h5 (the calibrated scene run by
# gouge fe) compared around the peak; and the same scene with e0 everywhere (the profile's
# line removed) as the control. Table: scripts/band_position_table.py.
#
# usage: bash scripts/band_position_study.sh [--output DIR] [--cells "400:1 400:2 ..."] [--jobs J]
#                                            [--gouge BINARY] [--no-setup]
# Resumable: what is finished is kept and skipped.
set -euo pipefail
cd "$(dirname "$0")/.."
out=output/band_position cells="400:1 400:2 400:3 1600:1 1600:2 1600:3" jobs=2 gouge=build/apps/gouge setup=1
one=""
while [ $# -gt 0 ]; do
  case "$1" in
    --output) out=$2; shift ;;
    --cells) cells=$2; shift ;;
    --jobs) jobs=$2; shift ;;
    --gouge) gouge=$2; shift ;;
    --no-setup) setup=0 ;;
    --one) one=$2; shift ;;  # internal: the pipeline of one cell N:SEED
    *) echo "band_position_study.sh: unknown argument '$1' (see the usage at the top of the script)" >&2; exit 2 ;;
  esac
  shift
done
source scripts/study_lib.sh

if [ -n "$one" ]; then
  disks=${one%%:*} seed=${one##*:}
  length=40
  [ "$disks" -ge 1600 ] && length=80
  run="$out/n${disks}_s${seed}"
  dem_run "$run" examples/shear_cell_quick.prm --set "Cell/Number of disks=$disks" \
    --set "Cell/Cell length=$length" --set "Cell/Seed=$seed" --set 'Protocol/Shear strain=2' \
    --set 'Protocol/Elastic probe=true' --set 'Protocol/Preparation friction=0' \
    --set 'Protocol/Relaxation maximum time=200000' --set 'Output/Snapshots per unit strain=40' \
    --set 'Output/VTK=false'
  peak=$(/usr/bin/python3 scripts/transfer_table.py peak-window "$run/run.h5")
  [ -f "$run/cg_peak/fields.h5" ] ||
    "$gouge" cg "$run/run.h5" --strain-window "$peak" --no-vtk --output "$run/cg_peak" --quiet
  [ -f "$run/cg/fields.h5" ] || "$gouge" cg "$run/run.h5" --strain-window "1:1e9" --no-vtk --output "$run/cg" --quiet
  if [ ! -f "$run/calibration/calibration.h5" ]; then
    code=0
    "$gouge" calibrate "$run/run.h5" "$run/cg_peak/fields.h5" "$run/cg/fields.h5" --output "$run/calibration" \
      --profile-points 0 > "$run/calibration.log" 2>&1 || code=$?
    [ "$code" -eq 0 ] || [ "$code" -eq 3 ] || { echo "band_position_study: $run: calibrate exit $code"; exit 0; }
  fi
  fe="$run/calibration/scene_check/fe.h5"
  if [ -f "$fe" ] && [ ! -f "$run/compare_peak/compare.h5" ]; then
    "$gouge" compare "$fe" "$run/cg_peak/fields.h5" --output "$run/compare_peak" --quiet > "$run/compare_peak.log" 2>&1 ||
      echo "band_position_study: $run: no comparison (see $run/compare_peak.log)"
  fi
  # The control: the same scene with the uniform e0 (its line of the profile removed).
  if grep -q "Initial void ratio profile" "$run/calibration/calibrated.prm" && [ ! -f "$run/compare_uniform/compare.h5" ]; then
    grep -v "Initial void ratio profile" "$run/calibration/calibrated.prm" > "$run/uniform.prm"
    "$gouge" fe "$run/uniform.prm" --output "$run/fe_uniform" > "$run/fe_uniform.log" 2>&1 || true
    [ -f "$run/fe_uniform/fe.h5" ] &&
      { "$gouge" compare "$run/fe_uniform/fe.h5" "$run/cg_peak/fields.h5" --output "$run/compare_uniform" --quiet \
          > "$run/compare_uniform.log" 2>&1 || echo "band_position_study: $run: no uniform comparison"; }
  fi
  exit 0
fi

study_setup "$setup"
mkdir -p "$out"
start=$(date +%s)
echo $cells | tr ' ' '\n' | xargs -P "$jobs" -I{} bash "$0" --no-setup --output "$out" --gouge "$gouge" --one {}
/usr/bin/python3 scripts/band_position_table.py "$out" --cells $cells
echo "band_position_study: $(( $(date +%s) - start )) s"
