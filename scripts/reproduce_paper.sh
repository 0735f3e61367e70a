#!/usr/bin/env bash
# The paper reproduced: the study examples/paper_study.prm (mu from 1e-4 to 8, rotating
# and non-rotating disks, five packings) through `gouge sweep`, two field runs (mu = 0.5,
# the quick scene's 1600-disk cell with snapshots), then every figure and the table of
# Gouge's numbers beside the paper's (docs/reproduction.md).
#
# usage: bash scripts/reproduce_paper.sh [--quick | --converged] [--output DIR] [--set 'S/E=V']...
#   --quick       one seed, seven mu, shear strain 2, field runs on 400 disks: a few minutes
#   --converged   the paper's cell for both rotations at mu >= 1, with v0 halved at mu = 4
#                 and 8, where the limits study found the default's rate not converged
#                 (docs/reproduction.md, "The limits, converged"): about 1.5 h on 2 cores
#   --output DIR  runs and figures (default output/paper, output/paper-quick with --quick)
#   --set S/E=V   passed to every run (e.g. a reduced cell); repeatable
#   --gouge PATH  the gouge binary (default build/apps/gouge); --no-setup skips set-up and build
# Resumable: finished runs are kept, unfinished ones resume from their checkpoints.
set -euo pipefail
cd "$(dirname "$0")/.."
quick=0 converged=0 out="" gouge=build/apps/gouge setup=1
sets=()
while [ $# -gt 0 ]; do
  case "$1" in
    --quick) quick=1 ;;
    --converged) converged=1 ;;
    --output) out=$2; shift ;;
    --gouge) gouge=$2; shift ;;
    --no-setup) setup=0 ;;
    --set) sets+=(--set "$2"); shift ;;
    *) echo "reproduce_paper.sh: unknown argument '$1' (see the usage at the top of the script)" >&2; exit 2 ;;
  esac
  shift
done
if [ "$quick" = 1 ] && [ "$converged" = 1 ]; then
  echo "reproduce_paper.sh: --quick and --converged exclude each other" >&2
  exit 2
fi
if [ "$setup" = 1 ]; then
  bash scripts/setup.sh
  bash scripts/build.sh
fi
study_sets=() field_sets=(--set 'Cell/Number of disks=1600' --set 'Cell/Cell length=80')
if [ "$quick" = 1 ]; then
  out=${out:-output/paper-quick}
  study_sets=(--set 'Sweep/Values 1=0.0001 | 2e-3, 0.1 | 2e-3, 0.3 | 1e-3, 0.5 | 5e-4, 1 | 5e-4, 2 | 2.5e-4, 8 | 1.25e-4, 0.0001 | 1e-3, 8 | 6.25e-5'
              --set 'Sweep/Values 3=1' --set 'Protocol/Shear strain=2')
  field_sets=()
elif [ "$converged" = 1 ]; then
  out=${out:-output/paper-converged}
else
  out=${out:-output/paper}
fi
mkdir -p "$out"
start=$(date +%s)

# The study: mu_s, mu_h and the modes of every run in $out/study/summary.csv.
status=0
"$gouge" sweep examples/paper_study.prm --output "$out/study" "${study_sets[@]}" "${sets[@]}" || status=$?
# Exit 3: some runs stopped (unstable or unreliable); they are in the table with their status.
[ "$status" -eq 0 ] || [ "$status" -eq 3 ] || exit "$status"
# The paper's cell (1600 disks, L = 80) for the non-rotating disks at mu >= 1, where the
# 400-disk cell is too thin (docs/reproduction.md): v0 doubled with the gap, so I is the
# study's. Not in --quick.
# --converged: both rotations there, and v0 halved at mu = 4 and 8 (the limits study).
size_values=('Sweep/Values 1=1 | 1e-3, 2 | 5e-4, 4 | 2.5e-4, 8 | 2.5e-4' 'Sweep/Values 2=false')
if [ "$converged" = 1 ]; then
  size_values=('Sweep/Values 1=1 | 1e-3, 2 | 5e-4, 4 | 1.25e-4, 8 | 1.25e-4' 'Sweep/Values 2=true, false')
fi
if [ "$quick" = 0 ]; then
  status=0
  "$gouge" sweep examples/paper_study.prm --output "$out/size" \
    --set "${size_values[0]}" --set "${size_values[1]}" \
    --set 'Cell/Number of disks=1600' --set 'Cell/Cell length=80' --set 'Protocol/Shear strain=2' \
    "${sets[@]}" || status=$?
  [ "$status" -eq 0 ] || [ "$status" -eq 3 ] || exit "$status"
fi
study_end=$(date +%s)

# The field runs for Figs. "test", "dfield" and "slid_roll": mu = 0.5, both rotations,
# one packing, 50 snapshots per unit strain (one every 0.02 of strain, so that the
# displacement window of Fig. "dfield", 0.1 of strain: paper_figures.py --span, starts
# and ends on a snapshot).
status=0
# Their strain and snapshots come after --set: the figures need strain 1.5.
"$gouge" sweep examples/paper_study.prm --output "$out/fields" \
  --set 'Sweep/Values 1=0.5 | 5e-4' --set 'Sweep/Values 3=1' "${field_sets[@]}" "${sets[@]}" \
  --set 'Protocol/Shear strain=2' --set 'Output/Snapshots per unit strain=50' || status=$?
[ "$status" -eq 0 ] || [ "$status" -eq 3 ] || exit "$status"
# The coarse-grained velocity around strain 1.5 for the vorticity panel of Fig. "slid_roll".
"$gouge" cg "$out/fields/run_0000/run.h5" --strain-window 1.45:1.55 --no-snapshots --no-vtk --bootstrap 0 \
  --output "$out/fields/run_0000/cg_window" --quiet
end=$(date +%s)

# The full study as the file defines it writes its table into docs/reproduction.md.
docs=()
if [ "$quick" = 0 ] && [ "$converged" = 0 ] && [ "${#sets[@]}" = 0 ]; then docs=(--docs docs/reproduction.md); fi
/usr/bin/python3 scripts/paper_figures.py --study "$out/study" --fields "$out/fields" --size "$out/size" --output "$out" \
  --wall-time "$((study_end - start))" --fields-wall-time "$((end - study_end))" "${docs[@]}"
# The full study keeps its tables and figures in docs/reproduction/, which docs/reproduction.md
# shows beside its table (the field figures, dfield and slid_roll, included, and Fig. quake's
# quake_event.png with the series it draws).
if [ "${#docs[@]}" -gt 0 ]; then
  cp "$out/study/summary.csv" docs/reproduction/study_summary.csv
  cp "$out/size/summary.csv" docs/reproduction/paper_cell_summary.csv
  for f in mu_mu.csv modes_mu.csv comparison.csv test.png mu_mu.png modes_mu.png dfield.png slid_roll.png quakes.png \
           quake_event.png quake_event.csv; do
    if [ -e "$out/$f" ]; then cp "$out/$f" "docs/reproduction/$f"; fi
  done
fi
echo "reproduce_paper: study $((study_end - start)) s, field runs $((end - study_end)) s of wall time"
echo "reproduce_paper: figures in $out/*.png, the comparison in $out/reproduction.md"
