#!/usr/bin/env bash
# The coupling's transfer test (docs/coupling.md, "Transfer test"): the Cosserat model
# calibrated on the quick cell predicts, with `gouge fe`, a cell twice as tall and a
# denser preparation sheared through its peak; each prediction is compared with the DEM
# run of that cell. Every DEM run has the elastic probe (G and nu of its own packing).
#
# usage: bash scripts/transfer_test.sh [--output DIR] [--disks N] [--length L] [--strain S]
#                                      [--profile-points N] [--law LAW] [--gouge PATH] [--no-setup]
#   --disks N   the quick cell's disks (default 400); the tall cell has 2N on the same L
#   --length L  the cell length (default 40)
#   --strain S  shear strain of every run (default 2)
#   --profile-points N  of gouge calibrate's profile likelihood (default 5; 0: none, faster)
#   --law LAW   gouge calibrate's --law (default all: the lowest AIC of the three)
# Runs: DIR/quick (the quick scene), DIR/tall (2N disks, relaxed to rest: four times
# the relaxation time), DIR/dense ('Preparation friction' = 0, 200 snapshots per unit
# strain for its short windows). Writes DIR/transfer.csv and DIR/transfer.md
# (scripts/transfer_table.py). Resumable: a finished step is not redone.
set -euo pipefail
cd "$(dirname "$0")/.."
out=output/transfer disks=400 length=40 strain=2 profile_points=5 law=all gouge=build/apps/gouge setup=1
while [ $# -gt 0 ]; do
  case "$1" in
    --output) out=$2; shift ;;
    --disks) disks=$2; shift ;;
    --length) length=$2; shift ;;
    --strain) strain=$2; shift ;;
    --profile-points) profile_points=$2; shift ;;
    --law) law=$2; shift ;;
    --gouge) gouge=$2; shift ;;
    --no-setup) setup=0 ;;
    *) echo "transfer_test.sh: unknown argument '$1' (see the usage at the top of the script)" >&2; exit 2 ;;
  esac
  shift
done
source scripts/study_lib.sh
study_setup "$setup"
scene=examples/shear_cell_quick.prm
mkdir -p "$out"
start=$(date +%s)
# dem NAME --set ... : one DEM run of the cell (study_lib.sh, dem_run).
dem() {
  local name=$1
  shift
  dem_run "$out/$name" "$scene" --set "Cell/Cell length=$length" --set "Protocol/Shear strain=$strain" \
    --set 'Protocol/Elastic probe=true' --set 'Output/VTK=false' "$@"
}
dem quick --set "Cell/Number of disks=$disks"
dem tall --set "Cell/Number of disks=$((2 * disks))" --set 'Protocol/Relaxation maximum time=200000'
dem dense --set "Cell/Number of disks=$disks" --set 'Protocol/Preparation friction=0' \
  --set 'Output/Snapshots per unit strain=200'
dem_end=$(date +%s)

# Fields: the steady windows (second half of the shear) and, for the dense run, the
# window around its peak as well (the strain of the largest mu*, +-0.1).
cg() {  # cg RUN WINDOW NAME
  [ -f "$out/$1/$3/fields.h5" ] || "$gouge" cg "$out/$1/run.h5" --strain-window "$2" --no-vtk --output "$out/$1/$3" --quiet
}
half=$(/usr/bin/python3 -c "print($strain / 2)")
for run in quick tall dense; do cg "$run" "$half:1e9" cg; done
peak=$(/usr/bin/python3 scripts/transfer_table.py peak-window "$out/dense/run.h5")
cg dense "$peak" cg_peak

# Calibrations: the quick cell (the model that is transferred) and the dense one itself.
calibrate() {  # calibrate RUN FIELDS...
  local run=$1
  shift
  [ -f "$out/$run/calibration/calibrated.prm" ] && return
  local status=0
  "$gouge" calibrate "$out/$run/run.h5" "$@" --output "$out/$run/calibration" --profile-points "$profile_points" \
    --law "$law" > "$out/$run/calibration.log" || status=$?
  [ "$status" -eq 0 ] || [ "$status" -eq 3 ] || exit "$status"
}
calibrate quick "$out/quick/cg/fields.h5"
calibrate dense "$out/dense/cg_peak/fields.h5" "$out/dense/cg/fields.h5"
# A failed fit (exit 3: e.g. a calibrated scene that gouge fe cannot run) has no model to
# predict with: its rows say so in the table instead (scripts/transfer_table.py).
fit_failed() {  # fit_failed RUN
  [ -n "$(/usr/bin/python3 scripts/attribute.py "$out/$1/calibration/calibration.h5" @failures)" ]
}

# Predictions: the quick cell's calibrated.prm on another DEM cell (its gap at the
# shear's start, as unloaded height; its strain; cells resolving the length).
predict() {  # predict CALIBRATED_RUN TARGET_RUN NAME
  local prm="$out/$3.prm"
  if [ ! -f "$out/$3/fe.h5" ]; then
    /usr/bin/python3 scripts/transfer_table.py scene "$out/$1/calibration" "$out/$2/run.h5" > "$prm"
    "$gouge" fe "$prm" --output "$out/$3" > "$out/$3.log"
  fi
}
if ! fit_failed quick; then
  predict quick quick fe_quick
  predict quick tall fe_tall
  predict quick dense fe_dense
fi
fit_failed dense || predict dense dense fe_dense_self
compare() {  # compare FE FIELDS NAME [--cross-cell]
  [ -f "$out/$1/fe.h5" ] || return 0
  [ -f "$out/$3/compare.h5" ] || "$gouge" compare "$out/$1/fe.h5" "$2" --output "$out/$3" --quiet "${@:4}"
}
compare fe_quick "$out/quick/cg/fields.h5" cmp_quick
# The quick cell's model predicting other runs: a cross-cell comparison, said so.
compare fe_tall "$out/tall/cg/fields.h5" cmp_tall --cross-cell
compare fe_dense "$out/dense/cg_peak/fields.h5" cmp_dense_peak --cross-cell
compare fe_dense "$out/dense/cg/fields.h5" cmp_dense --cross-cell
compare fe_dense_self "$out/dense/cg_peak/fields.h5" cmp_dense_self_peak
end=$(date +%s)
/usr/bin/python3 scripts/transfer_table.py table "$out" --wall-time "$((end - start))" --dem-wall-time "$((dem_end - start))"
echo "transfer_test: $((end - start)) s of wall time (DEM $((dem_end - start)) s); table $out/transfer.md"
