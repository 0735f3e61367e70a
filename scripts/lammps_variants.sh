#!/usr/bin/env bash
# The measured effect of the deck's mapping choices (docs/lammps.md, "What differs"):
# on the decks of a finished scripts/lammps_compare.sh DIR, LAMMPS reruns the same start
# with one choice changed, and the table gives mu_s against the mapped deck's.
#   undamped:    pair_coeff without damping (gamma' = 0, so no tangential damping
#                either): the damping form (1, 2) and the Coulomb cap on the whole force
#                (3) then coincide with Gouge's
#   damping_x10: gamma' ten times the mapped value: how much the damping's size moves mu_s
# Writes DIR/variants.csv (rotation, variant, mu_s, mu_s_err, z against the mapped deck).
# usage: scripts/lammps_variants.sh DIR [--gouge BIN] [--rotation "true false"]
set -euo pipefail
cd "$(dirname "$0")/.."
out=$1
shift
gouge=build/apps/gouge rotations="true false"
while [ $# -gt 0 ]; do
  case $1 in
    --gouge) gouge=$2; shift ;;
    --rotation) rotations=$2; shift ;;
    *) echo "lammps_variants.sh: unknown argument $1" >&2; exit 2 ;;
  esac
  shift
done
gouge=$(realpath "$gouge")
for rotation in $rotations; do
  case_dir=$out/rotation_$rotation
  for variant in undamped damping_x10; do
    v=$case_dir/variant_$variant
    if [ ! -f "$v/run/run.h5" ]; then
      rm -rf "$v" && mkdir -p "$v"
      cp "$case_dir"/deck/{data.gouge,in.gouge,scene.prm,gouge_export.txt} "$v"
      # pair_coeff * * hooke KN GAMMA tangential linear_history KT XGAMMAT MU damping mass_velocity
      case $variant in
        undamped) awk '$1 == "pair_coeff" { $6 = 0 } { print }' "$v/in.gouge" > "$v/in.tmp" ;;
        damping_x10) awk '$1 == "pair_coeff" { $6 = 10 * $6 } { print }' "$v/in.gouge" > "$v/in.tmp" ;;
      esac
      mv "$v/in.tmp" "$v/in.gouge"
      echo "lammps_variants.sh: rotation $rotation, $variant: $(grep '^pair_coeff' "$v/in.gouge")"
      (cd "$v" && lmp -in in.gouge > lmp.out)
      "$gouge" import-lammps "$v" --output "$v/run" > "$v/import.log"
    fi
  done
done
/usr/bin/python3 - "$out" $rotations <<'PY'
import csv, os, sys
sys.path.insert(0, "python")
import gouge
out, rotations = sys.argv[1], sys.argv[2:]
rows = []
for rotation in rotations:
    case = os.path.join(out, f"rotation_{rotation}")
    base = gouge.read_run(os.path.join(case, "imported_np1", "run.h5"))["summary"].attrs
    for variant in ("mapped", "undamped", "damping_x10"):
        path = os.path.join(case, "imported_np1" if variant == "mapped" else f"variant_{variant}/run", "run.h5")
        s = gouge.read_run(path)["summary"].attrs
        z = 0.0 if variant == "mapped" else (s["mu_s"] - base["mu_s"]) / (s["mu_s_err"] ** 2 + base["mu_s_err"] ** 2) ** 0.5
        rows.append(dict(rotation=rotation, variant=variant, mu_s=s["mu_s"], mu_s_err=s["mu_s_err"], z=z))
with open(os.path.join(out, "variants.csv"), "w", newline="") as f:
    w = csv.DictWriter(f, fieldnames=list(rows[0]))
    w.writeheader()
    w.writerows(rows)
for r in rows:
    print(f"rotation {r['rotation']:5} {r['variant']:12} mu_s {r['mu_s']:.4f} +- {r['mu_s_err']:.4f}  z {r['z']:+.2f}")
PY
