#!/usr/bin/env bash
# Gouge's engine against LAMMPS on one scene (docs/lammps.md, "Gouge against LAMMPS"):
# for rotating and non-rotating disks, export the prepared packing, run its deck with
# LAMMPS on each of --ranks MPI ranks, import, run the same scene with gouge dem, and
# coarse-grain every run; then scripts/lammps_table.py writes DIR/engines.csv and
# DIR/engines.md (mu_s of both, the CG profiles' agreement, the round trip, the wall time
# per particle-step). Resumable: a finished step is skipped.
#
# usage: scripts/lammps_compare.sh [--no-setup] [--gouge BIN] [--output DIR]
#          [--disks N] [--length L] [--strain S] [--velocity V0] [--ranks "1 2"]
#          [--rotation "true false"]
set -euo pipefail
cd "$(dirname "$0")/.."
source scripts/study_lib.sh
setup=1 gouge=build/apps/gouge out=output/lammps disks=400 length=40 strain=0.6 velocity=1e-3 ranks=1
rotations="true false"
while [ $# -gt 0 ]; do
  case $1 in
    --no-setup) setup=0 ;;
    --gouge) gouge=$2; shift ;;
    --output) out=$2; shift ;;
    --disks) disks=$2; shift ;;
    --length) length=$2; shift ;;
    --strain) strain=$2; shift ;;
    --velocity) velocity=$2; shift ;;
    --ranks) ranks=$2; shift ;;
    --rotation) rotations=$2; shift ;;
    *) echo "lammps_compare.sh: unknown argument $1" >&2; exit 2 ;;
  esac
  shift
done
study_setup "$setup"
command -v lmp > /dev/null || { echo "lammps_compare.sh: no lmp (apt-get install lammps; scripts/setup.sh does)" >&2; exit 2; }
gouge=$(realpath "$gouge")
mkdir -p "$out"
elapsed() { awk -v a="$1" -v b="$(date +%s.%N)" 'BEGIN { printf "%.3f\n", b - a }'; }
# mpirun as root needs its consent (docs/install.md); a run on one rank needs no mpirun.
mpi=(mpirun --oversubscribe)
if [ "$(id -u)" = 0 ]; then mpi+=(--allow-run-as-root); fi

for rotation in $rotations; do
  case_dir=$out/rotation_$rotation
  mkdir -p "$case_dir"
  set_args=(--set "Cell/Number of disks=$disks" --set "Cell/Cell length=$length"
            --set "Protocol/Shear strain=$strain" --set "Loading/Shear velocity=$velocity"
            --set "Material/Rotation=$rotation" --set "Output/VTK=false")
  scene=examples/shear_cell_quick.prm
  # Gouge's own run, timed; its preparation is the export's, timed below.
  if ! run_finished "$case_dir/gouge"; then
    rm -rf "$case_dir/gouge"
    start=$(date +%s.%N)
    "$gouge" dem "$scene" --output "$case_dir/gouge" "${set_args[@]}" > "$case_dir/gouge.log"
    elapsed "$start" > "$case_dir/gouge.seconds"
  fi
  # One export (Gouge's preparation, timed: gouge dem's preparation is the same), copied
  # into one folder per rank count.
  if [ ! -f "$case_dir/deck/export.seconds" ]; then
    rm -rf "$case_dir/deck"
    start=$(date +%s.%N)
    "$gouge" export-lammps "$scene" --output "$case_dir/deck" "${set_args[@]}" > "$case_dir/export.log"
    elapsed "$start" > "$case_dir/deck/export.seconds"
  fi
  for r in $ranks; do
    deck=$case_dir/lammps_np$r
    if [ ! -f "$deck/done" ]; then
      rm -rf "$deck" "$case_dir/imported_np$r"
      mkdir -p "$deck"
      cp "$case_dir"/deck/{data.gouge,in.gouge,scene.prm,gouge_export.txt} "$deck"
      echo "lammps_compare.sh: LAMMPS on $r rank(s), rotation $rotation ($deck)"
      if [ "$r" = 1 ]; then
        (cd "$deck" && lmp -in in.gouge > lmp.out)
      else
        (cd "$deck" && "${mpi[@]}" -np "$r" lmp -in in.gouge > lmp.out)
      fi
      touch "$deck/done"
    fi
    if [ ! -f "$case_dir/imported_np$r/run.h5" ]; then
      "$gouge" import-lammps "$deck" --output "$case_dir/imported_np$r" > "$case_dir/import_np$r.log"
    fi
    [ -f "$case_dir/imported_np$r/cg/fields.h5" ] ||
      "$gouge" cg "$case_dir/imported_np$r/run.h5" --output "$case_dir/imported_np$r/cg" > "$case_dir/cg_np$r.log"
  done
  [ -f "$case_dir/gouge/cg/fields.h5" ] ||
    "$gouge" cg "$case_dir/gouge/run.h5" --output "$case_dir/gouge/cg" > "$case_dir/cg_gouge.log"
done
/usr/bin/python3 scripts/lammps_table.py "$out" --ranks "$ranks" --rotation "$rotations"
