#!/usr/bin/env bash
# The main job: installs what is missing, builds, runs the quick shear cell of the
# paper (examples/shear_cell_quick.prm) into output/quick/ and plots it.
# Idempotent: a finished, up-to-date DEM run is not run again (its plots and the coupling
# stages are redone); an unfinished one is resumed.
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/setup.sh
bash scripts/build.sh

scene=examples/shear_cell_quick.prm
out=output/quick
gouge=build/apps/gouge
# The elastic probe gives the calibration G and nu of the packing itself (docs/coupling.md).
# The in-run fields (docs/homogenization.md, "In-run fields") over strain 1 to 2 give the
# coupling its DEM fields: time averages every 1000 steps, free of the snapshots' aliasing.
probe=(--set 'Protocol/Elastic probe=true' --set 'Output/In-run fields=true')
status=""
if [ -f "$out/run.h5" ]; then
  status=$(/usr/bin/python3 scripts/attribute.py "$out/run.h5" /summary@status 2>/dev/null || true)
fi
if [ "$status" = "finished" ] && [ "$out/run.h5" -nt "$gouge" ] && [ "$out/run.h5" -nt "$scene" ]; then
  echo "main job: $out/run.h5 is finished and up to date"
elif [ -f "$out/checkpoint.h5" ] && [ "$status" = "running" ] && [ "$out/checkpoint.h5" -nt "$gouge" ]; then
  "$gouge" dem "$scene" --output "$out" --resume "${probe[@]}"
else
  if [ -e "$out" ]; then rm -rf "$out.previous"; mv "$out" "$out.previous"; echo "main job: kept the old run as $out.previous"; fi
  "$gouge" dem "$scene" --output "$out" "${probe[@]}"
fi
/usr/bin/python3 scripts/plot_run.py "$out/run.h5" "$out/timeseries.png"
/usr/bin/python3 scripts/plot_snapshot.py "$out/run.h5" -1 "$out/last_snapshot"
# Continuum fields of the critical state (second half of the shear) from the snapshots, and
# their profiles: beside the in-run fields ($out/fields.h5), for the VTK series and to see
# the snapshots' sampling bias.
"$gouge" cg "$out/run.h5" --strain-window 1:1e9 --output "$out/cg"
/usr/bin/python3 scripts/plot_profiles.py "$out/cg/fields.h5"
/usr/bin/python3 scripts/plot_profiles.py "$out/fields.h5"
# The coupling (docs/coupling.md): the Cosserat model calibrated from the run, run as a
# 2D FE layer of the same cell (calibrate runs calibrated.prm with gouge fe into $out/fe
# before it hands the scene over), and compared with the DEM through one observation
# operator. A calibration that does not converge or fails its checks (exit 3) still
# writes its last iterate; there is then nothing sound to compare.
status=0
"$gouge" calibrate "$out/run.h5" "$out/fields.h5" --output "$out/calibration" --profile-points 5 \
  --scene-check-output "$out/fe" || status=$?
[ "$status" -eq 0 ] || [ "$status" -eq 3 ] || exit "$status"
/usr/bin/python3 scripts/plot_calibration.py "$out/calibration/calibration.h5"
if [ "$status" -eq 0 ]; then
  "$gouge" compare "$out/fe/fe.h5" "$out/fields.h5" --output "$out/compare" --quiet
  /usr/bin/python3 scripts/plot_compare.py "$out/compare/compare.h5"
else
  echo "main job: the calibration failed (exit 3, its reasons in $out/calibration/calibration.h5); no comparison"
fi
echo "main job: data in $out/run.h5 and $out/cg/fields.h5; plots $out/timeseries.png,"
echo "          $out/last_snapshot_contacts.png, $out/last_snapshot_displacement.png, $out/cg/*.png;"
echo "          ParaView: $out/snapshots.pvd, $out/cg/fields.pvd"
echo "          coupling: $out/calibration/{calibration.h5,calibrated.prm,calibration.png},"
echo "          $out/fe/fe.h5, $out/compare/{compare.h5,compare.md,compare.csv,compare.png}"
exit "$status"
