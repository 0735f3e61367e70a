#!/usr/bin/python3
"""The table of scripts/lammps_compare.sh: Gouge's engine against LAMMPS on one scene.

usage: scripts/lammps_table.py DIR [--ranks "1 2"] [--rotation "true false"]

Writes DIR/engines.csv and DIR/engines.md, one row per engine and rank count:
- mu_s with its error, and z = (mu_s - mu_s of Gouge) / (combined error): the engines
  agree when |z| <= 2;
- the CG profiles against Gouge's (solid fraction, velocity_x, stress_yx, and spin for
  rotating disks): the RMS over the layer's bins (3 R0 from each plate's disks) of
  z = (difference) / (combined bootstrap error), and the relative difference of the
  layer's mean solid fraction. The solid fraction's profile carries the layering of one
  trajectory, which the window's errors do not cover: a LAMMPS run on other ranks (other
  rounding, the same physics) is compared with the run on one rank the same way
  (rms_z_*_vs_np1), the noise floor of any two trajectories;
- the round trip: the disks of the imported run's first snapshot against the data file
  Gouge exported (count, kind, largest difference in position and radius);
- the wall time per particle-step of the shear stage.
"""
import argparse
import csv
import os
import re
import sys

import numpy as np

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "python"))
import gouge  # noqa: E402

PROFILES = ["solid_fraction", "velocity_x", "stress_yx", "spin"]
MARGIN = 3.0  # R0 from the plates' disks: the layer's inside


def read_data_file(path):
    """Atoms of a data.gouge: id -> (type, radius, x, y)."""
    atoms = {}
    section = None
    for line in open(path):
        words = line.split()
        if not words:
            continue
        if words[0] in ("Atoms", "Velocities"):
            section = words[0]
            continue
        if section == "Atoms" and len(words) == 7:
            atoms[int(words[0])] = (int(words[1]), 0.5 * float(words[2]), float(words[4]), float(words[5]))
    return atoms


def round_trip(deck, imported):
    """(disks kept: 1/0, largest |dx|, largest |dr|) of the import's first snapshot."""
    atoms = read_data_file(os.path.join(deck, "data.gouge"))
    s = gouge.read_run(os.path.join(imported, "run.h5")).snapshot(0)
    pos, radius, kind = s["particles/position"], s["particles/radius"], s["particles/kind"]
    if len(radius) != len(atoms):
        return 0, float("inf"), float("inf")
    ids = np.arange(1, len(radius) + 1)
    ref = np.array([atoms[i] for i in ids])
    kept = int(np.all(ref[:, 0] - 1 == kind))
    dx = np.max(np.abs(pos - ref[:, 2:4]))
    dr = np.max(np.abs(radius - ref[:, 1]))
    return kept, float(dx), float(dr)


def loop_time(lmp_out):
    """(seconds, steps, atoms, procs) of the run's 'Loop time' line."""
    for line in open(lmp_out):
        m = re.match(r"Loop time of (\S+) on (\d+) procs for (\d+) steps with (\d+) atoms", line)
        if m:
            return float(m[1]), int(m[3]), int(m[4]), int(m[2])
    raise SystemExit(f"lammps_table.py: {lmp_out} has no 'Loop time' line: LAMMPS did not finish")


def export_entry(deck, key):
    for line in open(os.path.join(deck, "gouge_export.txt")):
        k, _, v = line.partition(" = ")
        if k == key:
            return v.strip()
    raise SystemExit(f"lammps_table.py: {deck}/gouge_export.txt has no {key}")


def profile_z(reference, other, fields):
    """RMS z per field of `other`'s profile against `reference`'s inside the layer, and
    the relative difference of the layer's mean solid fraction ("phi_mean")."""
    a, b = gouge.read_fields(reference), gouge.read_fields(other)
    y = a["profile/y"]
    lo = max(a.attrs["y_lo"], b.attrs["y_lo"]) + MARGIN
    hi = min(a.attrs["y_hi"], b.attrs["y_hi"]) - MARGIN
    inside = (y >= lo) & (y <= hi)
    out = {}
    for f in fields:
        va, ea = a["profile/" + f], a["profile_error/" + f]
        vb = np.interp(y, b["profile/y"], b["profile/" + f])
        eb = np.interp(y, b["profile/y"], b["profile_error/" + f])
        err = np.sqrt(ea**2 + eb**2)
        ok = inside & np.isfinite(va) & np.isfinite(vb) & (err > 0)
        z = (vb[ok] - va[ok]) / err[ok]
        out[f] = float(np.sqrt(np.mean(z**2))) if len(z) else float("nan")
        if f == "solid_fraction":
            out["phi_mean"] = float(np.mean(vb[ok]) / np.mean(va[ok]) - 1)
    return out


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("dir")
    ap.add_argument("--ranks", default="1")
    ap.add_argument("--rotation", default="true false")
    a = ap.parse_args()
    rows = []
    for rotation in a.rotation.split():
        case = os.path.join(a.dir, f"rotation_{rotation}")
        fields = [f for f in PROFILES if f != "spin" or rotation == "true"]
        g = gouge.read_run(os.path.join(case, "gouge", "run.h5"))
        gs = g["summary"].attrs
        export_seconds = float(open(os.path.join(case, "deck", "export.seconds")).read())
        gouge_seconds = float(open(os.path.join(case, "gouge.seconds")).read())
        start_step = int(export_entry(os.path.join(case, "deck"), "start_step"))
        atoms = int(gs["disks"]) + int(gs["plate_disks"])
        shear_steps = int(gs["steps"]) - start_step
        rows.append({
            "rotation": rotation, "engine": "gouge", "ranks": 1,
            "mu_s": gs["mu_s"], "mu_s_err": gs["mu_s_err"], "z": 0.0, "agrees": "",
            **{f"rms_z_{f}": "" for f in PROFILES}, "solid_fraction_mean_difference": "",
            "rms_z_solid_fraction_vs_np1": "", "rms_z_velocity_x_vs_np1": "",
            "disks_kept": "", "max_position_difference": "", "max_radius_difference": "",
            "shear_steps": shear_steps, "atoms": atoms,
            "ns_per_particle_step": 1e9 * (gouge_seconds - export_seconds) / (shear_steps * atoms),
        })
        for r in a.ranks.split():
            deck, imported = os.path.join(case, f"lammps_np{r}"), os.path.join(case, f"imported_np{r}")
            s = gouge.read_run(os.path.join(imported, "run.h5"))["summary"].attrs
            z = (s["mu_s"] - gs["mu_s"]) / np.hypot(s["mu_s_err"], gs["mu_s_err"])
            prof = profile_z(os.path.join(case, "gouge", "cg", "fields.h5"),
                             os.path.join(imported, "cg", "fields.h5"), fields)
            vs1 = {}
            if r != "1" and "1" in a.ranks.split():
                vs1 = profile_z(os.path.join(case, "imported_np1", "cg", "fields.h5"),
                                os.path.join(imported, "cg", "fields.h5"), ["solid_fraction", "velocity_x"])
            kept, dx, dr = round_trip(deck, imported)
            seconds, steps, n, procs = loop_time(os.path.join(deck, "lmp.out"))
            rows.append({
                "rotation": rotation, "engine": "lammps", "ranks": procs,
                "mu_s": s["mu_s"], "mu_s_err": s["mu_s_err"], "z": z, "agrees": "yes" if abs(z) <= 2 else "no",
                **{f"rms_z_{f}": prof.get(f, "") for f in PROFILES},
                "solid_fraction_mean_difference": prof["phi_mean"],
                "rms_z_solid_fraction_vs_np1": vs1.get("solid_fraction", ""),
                "rms_z_velocity_x_vs_np1": vs1.get("velocity_x", ""),
                "disks_kept": kept, "max_position_difference": dx, "max_radius_difference": dr,
                "shear_steps": steps, "atoms": n, "ns_per_particle_step": 1e9 * seconds / (steps * n),
            })
    with open(os.path.join(a.dir, "engines.csv"), "w", newline="") as f:
        w = csv.DictWriter(f, fieldnames=list(rows[0]))
        w.writeheader()
        w.writerows(rows)

    def fmt(v, spec):
        return format(v, spec) if isinstance(v, (int, float, np.floating)) else str(v)

    lines = ["| rotation | engine | ranks | μ_s | z vs Gouge | RMS z of the profiles vs Gouge (φ, v_x, σ_yx, ω) "
             "| mean φ vs Gouge | RMS z (φ, v_x) vs 1 rank | disks kept | ns per particle-step |",
             "|---|---|---|---|---|---|---|---|---|---|"]
    for r in rows:
        prof = ", ".join(fmt(r[f"rms_z_{f}"], ".2f") for f in PROFILES if r[f"rms_z_{f}"] != "")
        lines.append(f"| {r['rotation']} | {r['engine']} | {r['ranks']} | {r['mu_s']:.4f} ± {r['mu_s_err']:.4f} "
                     f"| {fmt(r['z'], '+.2f')} | {prof or '–'} | {fmt(r['solid_fraction_mean_difference'], '+.1e') or '–'} "
                     f"| {', '.join(fmt(r[k], '.2f') for k in ('rms_z_solid_fraction_vs_np1', 'rms_z_velocity_x_vs_np1') if r[k] != '') or '–'} "
                     f"| {fmt(r['disks_kept'], 'd') or '–'} "
                     f"| {r['ns_per_particle_step']:.0f} |")
    open(os.path.join(a.dir, "engines.md"), "w").write("\n".join(lines) + "\n")
    print("\n".join(lines))


if __name__ == "__main__":
    main()
