#!/usr/bin/env bash
# Which G the calibration should hold (docs/coupling.md, "Which G"): each run calibrated
# with G held at the elastic probe's small-strain value, at the secant of the loading
# curve, and fitted (gouge calibrate --shear-modulus), everything else at the defaults.
# Prints and writes DIR/shear_modulus_choice.csv: run, choice, G, ℓ, φ, ψ, χ², dof,
# Birge ratio, RMS z of h (the calibrated column's Δh(γ) against the DEM's bins, in the
# DEM's errors; the column is the exact 1D reduction of gouge fe's layer) and RMS z of μ*.
#
# usage: bash scripts/shear_modulus_choice.sh --output DIR NAME=RUN_DIR [NAME=RUN_DIR ...]
#   RUN_DIR holds run.h5 and fields.h5 (the in-run fields; else cg/fields.h5).
set -euo pipefail
cd "$(dirname "$0")/.."
gouge=build/apps/gouge out=
runs=()
while [ $# -gt 0 ]; do
  case "$1" in
    --output) out=$2; shift ;;
    --gouge) gouge=$2; shift ;;
    *=*) runs+=("$1") ;;
    *) echo "shear_modulus_choice.sh: unknown argument '$1' (see the usage at the top)" >&2; exit 2 ;;
  esac
  shift
done
[ -n "$out" ] && [ ${#runs[@]} -gt 0 ] || { echo "shear_modulus_choice.sh: --output DIR and NAME=RUN_DIR are required" >&2; exit 2; }
mkdir -p "$out"
for entry in "${runs[@]}"; do
  name=${entry%%=*} dir=${entry#*=}
  fields=$dir/fields.h5
  [ -f "$fields" ] || fields=$dir/cg/fields.h5
  for choice in probe secant free; do
    target=$out/$name/$choice
    [ -f "$target/calibration.h5" ] && continue
    echo "shear_modulus_choice: $name, G $choice"
    status=0
    "$gouge" calibrate "$dir/run.h5" "$fields" --shear-modulus "$choice" --profile-points 0 --output "$target" \
      --scene-check-output "$target/fe" > "$out/$name.$choice.log" 2>&1 || status=$?
    # 3: a failed fit or scene check, still written and tabulated; anything else stops.
    [ "$status" -eq 0 ] || [ "$status" -eq 3 ] || { tail -5 "$out/$name.$choice.log" >&2; exit "$status"; }
  done
done
PYTHONPATH=python /usr/bin/python3 - "$out" "${runs[@]}" <<'PY'
import csv, sys
import numpy as np
import gouge
out, runs = sys.argv[1], [r.split("=", 1)[0] for r in sys.argv[2:]]
rows = []
for name in runs:
    for choice in ("probe", "secant", "free"):
        f = gouge.read_calibration(f"{out}/{name}/{choice}/calibration.h5")
        p, d, m = f["parameters"], f["data"], f["model"]
        rms = {}
        for key, strain_key, err_key in (("dilation", "dilation_strain", "dilation_err"), ("mu", "mu_strain", "mu_err")):
            g, y, e = d[strain_key], d[key], d[err_key]
            keep = g <= d.attrs["dilation_fit_to"] if key == "dilation" else np.ones_like(g, bool)
            model = np.interp(g[keep], m["strain"], m[key])
            rms[key] = float(np.sqrt(np.mean(((model - y[keep]) / e[keep]) ** 2)))
        n_free = len([x for x in gouge.text(f["identifiability"].attrs["free"]).split(",") if x])
        dof = int(f.attrs["residual_count"]) - n_free
        rows.append({"run": name, "choice": choice, "G": p["shear_modulus"].attrs["value"],
                     "length": p["internal_length"].attrs["value"],
                     "friction_angle": p["friction_angle"].attrs["value"],
                     "dilatancy_angle": p["dilatancy_angle"].attrs["value"],
                     "chi2": f.attrs["chi2"], "dof": dof, "birge": f.attrs["birge_ratio"],
                     "rms_z_h": rms["dilation"], "rms_z_mu": rms["mu"],
                     "misfit": "yes" if gouge.text(f.attrs["model_misfit"]) else "no"})
with open(f"{out}/shear_modulus_choice.csv", "w", newline="") as fh:
    w = csv.DictWriter(fh, fieldnames=list(rows[0]))
    w.writeheader()
    for r in rows:
        w.writerow({k: (f"{v:.4g}" if isinstance(v, float) else v) for k, v in r.items()})
print("| run | G from | G | ℓ | φ | ψ | χ²/dof | Birge | RMS z of h | RMS z of μ* |")
print("|---|---|---|---|---|---|---|---|---|---|")
for r in rows:
    print(f"| {r['run']} | {r['choice']} | {r['G']:.4g} | {r['length']:.3g} | {r['friction_angle']:.3g} | "
          f"{r['dilatancy_angle']:.3g} | {r['chi2']:.0f}/{r['dof']} | {r['birge']:.2f} | {r['rms_z_h']:.2f} | {r['rms_z_mu']:.2f} |")
PY
