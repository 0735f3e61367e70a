#!/usr/bin/env bash
# Large cells: Gouge's engine beside LAMMPS, and the pipeline export -> LAMMPS -> import
# -> cg (docs/scaling.md). For each --tiles K: the quick scene's prepared cell (1600 disks,
# L = 80) repeated K x K times and settled (gouge export-lammps --tile K, as
# gouge_bench_dem --tile K builds it), run for --steps steps by LAMMPS on each of --ranks
# and by Gouge's engine (gouge_bench_dem, 3 timed blocks), then imported and
# coarse-grained. Writes DIR/scaling.csv (one row per stage and engine: wall seconds, ns
# per particle-step where it applies, peak memory) and prints it. Resumable: a stage
# whose row is in DIR/rows/ is skipped.
#
# usage: scripts/scaling_study.sh [--no-setup] [--build DIR] [--output DIR]
#          [--tiles "2 8"] [--steps 2000] [--ranks "1 2"]
set -euo pipefail
cd "$(dirname "$0")/.."
source scripts/study_lib.sh
setup=1 build=build out=output/scaling tiles="2 8" steps=2000 ranks="1 2"
while [ $# -gt 0 ]; do
  case $1 in
    --no-setup) setup=0 ;;
    --build) build=$2; shift ;;
    --output) out=$2; shift ;;
    --tiles) tiles=$2; shift ;;
    --steps) steps=$2; shift ;;
    --ranks) ranks=$2; shift ;;
    *) echo "scaling_study.sh: unknown argument $1" >&2; exit 2 ;;
  esac
  shift
done
study_setup "$setup"
out=$(realpath -m "$out")
command -v lmp > /dev/null || { echo "scaling_study.sh: no lmp (scripts/setup.sh installs it)" >&2; exit 2; }
gouge=$(realpath "$build/apps/gouge") bench=$(realpath "$build/benchmarks/gouge_bench_dem")
mkdir -p "$out/rows"
mpi=(mpirun --oversubscribe)
if [ "$(id -u)" = 0 ]; then mpi+=(--allow-run-as-root); fi

# timed NAME TILE ENGINE RANKS PARTICLE_STEPS COMMAND...: runs COMMAND under /usr/bin/time
# and writes its row (wall seconds, ns per particle-step, peak resident memory in MiB).
timed() {
  local name=$1 tile=$2 engine=$3 r=$4 work=$5
  shift 5
  local row=$out/rows/$name.csv
  [ -f "$row" ] && return 0
  echo "scaling_study.sh: $name"
  /usr/bin/time -f "%e %M" -o "$out/rows/$name.time" "$@" > "$out/rows/$name.log" 2>&1
  read -r wall kib < "$out/rows/$name.time"
  awk -v n="$name" -v t="$tile" -v e="$engine" -v r="$r" -v w="$work" -v s="$wall" -v k="$kib" 'BEGIN {
    ns = w > 0 ? sprintf("%.1f", 1e9 * s / w) : ""
    printf "%s,%s,%s,%s,%s,%s,%.1f\n", n, t, e, r, s, ns, k / 1024 }' > "$row"
}

for tile in $tiles; do
  dir=$out/tile$tile
  mkdir -p "$dir"
  sets=(--set "Output/VTK=false")
  timed "export_tile$tile" "$tile" export 1 0 \
    "$gouge" export-lammps examples/shear_cell_quick.prm --tile "$tile" --steps "$steps" --output "$dir/deck" "${sets[@]}"
  atoms=$(awk -F' = ' '$1 ~ /_count$/ { n += $2 } END { print n }' "$dir/deck/gouge_export.txt")
  run_steps=$(awk -F' = ' '$1 == "steps" { print $2 }' "$dir/deck/gouge_export.txt")
  for r in $ranks; do
    run=$dir/lammps_np$r
    if [ ! -f "$out/rows/lammps_tile${tile}_np$r.csv" ]; then
      rm -rf "$run" && mkdir -p "$run"
      cp "$dir"/deck/{data.gouge,in.gouge,scene.prm,gouge_export.txt} "$run"
    fi
    if [ "$r" = 1 ]; then
      (cd "$run" && timed "lammps_tile${tile}_np$r" "$tile" lammps "$r" $((atoms * run_steps)) lmp -in in.gouge)
    else
      (cd "$run" && timed "lammps_tile${tile}_np$r" "$tile" lammps "$r" $((atoms * run_steps)) "${mpi[@]}" -np "$r" lmp -in in.gouge)
    fi
  done
  timed "gouge_tile$tile" "$tile" gouge 1 0 "$bench" --tile "$tile" --steps "$run_steps" --repeats 3
  timed "import_tile$tile" "$tile" import 1 0 "$gouge" import-lammps "$dir/lammps_np1" --output "$dir/run"
  timed "cg_tile$tile" "$tile" cg 1 0 "$gouge" cg "$dir/run/run.h5" --output "$dir/run/cg"
done
/usr/bin/python3 scripts/scaling_table.py "$out"
