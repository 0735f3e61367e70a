#!/usr/bin/python3
"""The table of scripts/bending_study.sh: per rolling friction mu_r, the calibrated l and
B = 2 G l^2, and the couple-stress/curvature lines m_y/(p0 R0) against R0 d_y(spin)/rate
of the DEM (calibration.h5 /direct couple_slope, couple_stress) and of the calibrated
column observed at the same bins (model_couple_slope, model_couple_stress). Writes
OUT/bending.csv and OUT/bending.md and prints the latter.

usage: bending_table.py OUT MU_R...
"""
import csv
import math
import os
import sys

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "python"))
import gouge  # noqa: E402


def row(out, mur):
    c = gouge.read_calibration(os.path.join(out, f"mu_r_{mur}", "calibration", "calibration.h5"))
    p, d = c["parameters"], c["direct"]
    value = lambda name: p.groups[name].attrs["value"]  # noqa: E731
    error = lambda name: p.groups[name].attrs["error"]  # noqa: E731
    G, ell = value("shear_modulus"), value("internal_length")
    eG, el = error("shear_modulus"), error("internal_length")
    la = p.groups["internal_length"].attrs
    identified = bool(la.get("identified", 0))
    profile = (la.get("profile_lower", math.nan), la.get("profile_upper", math.nan))
    B = 2 * G * ell ** 2
    eB = B * math.hypot(eG / G if math.isfinite(eG) else 0, 2 * el / ell if math.isfinite(el) else 0)
    slope, slope_err = d.groups["couple_slope"].attrs["value"], d.groups["couple_slope"].attrs["error"]
    mean, mean_err = d.groups["couple_stress"].attrs["value"], d.groups["couple_stress"].attrs["error"]
    model_slope, model_mean = d.attrs["model_couple_slope"], d.attrs["model_couple_stress"]
    # The column's line and the DEM's agree where they differ by at most 2 of the DEM's sigma.
    agrees = abs(model_slope - slope) <= 2 * slope_err
    return {"mu_r": mur, "internal_length": ell, "internal_length_err": el, "length_identified": identified,
            "profile_lower": profile[0], "profile_upper": profile[1],
            "shear_modulus": G,
            "bending_B": B, "bending_B_err": eB, "dem_slope": slope, "dem_slope_err": slope_err,
            "dem_mean": mean, "dem_mean_err": mean_err, "column_slope": model_slope, "column_mean": model_mean,
            "slope_ratio": model_slope / slope if slope else math.nan, "agrees": agrees,
            "birge": c.attrs.get("birge_ratio", math.nan), "misfit": bool(gouge.text(c.attrs.get("model_misfit", ""))),
            "scene_failed": bool(gouge.text(c.attrs.get("failures", "")))}


def main():
    out, murs = sys.argv[1], sys.argv[2:]
    rows = [row(out, m) for m in murs]
    with open(os.path.join(out, "bending.csv"), "w", newline="") as f:
        w = csv.DictWriter(f, fieldnames=list(rows[0]))
        w.writeheader()
        w.writerows(rows)
    lines = ["| μ_r | ℓ / R0 (profile-likelihood interval; nan: open) | B = 2Gℓ² | DEM slope | DEM mean m_y/(p0 R0) | column slope | column mean | "
             "column / DEM slope | agree (2σ) | Birge |", "|---|---|---|---|---|---|---|---|---|---|"]
    for r in rows:
        length = (f"{r['internal_length']:.3g} ± {r['internal_length_err']:.2g}" if r["length_identified"]
                  else f"{r['internal_length']:.3g} (not identified)")
        length += f"; profile [{r['profile_lower']:.2g}, {r['profile_upper']:.2g}]"
        lines.append(f"| {r['mu_r']} | {length} | "
                     f"{r['bending_B']:.3g} ± {r['bending_B_err']:.2g} | {r['dem_slope']:.3g} ± {r['dem_slope_err']:.2g} | "
                     f"{r['dem_mean']:.2g} ± {r['dem_mean_err']:.1g} | {r['column_slope']:.3g} | {r['column_mean']:.2g} | "
                     f"{r['slope_ratio']:.3g} | {'yes' if r['agrees'] else 'no'} | {r['birge']:.3g}"
                     f"{' (misfit)' if r['misfit'] else ''}{'; calibrated.prm failed its check' if r['scene_failed'] else ''} |")
    text = "\n".join(lines) + "\n"
    with open(os.path.join(out, "bending.md"), "w") as f:
        f.write(text)
    print(text)


if __name__ == "__main__":
    main()
