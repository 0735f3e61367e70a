#!/usr/bin/python3
"""The transfer test's helpers (scripts/transfer_test.sh, docs/coupling.md).

  transfer_table.py scene CAL_DIR TARGET_RUN.h5
      prints CAL_DIR/calibrated.prm made for the DEM cell of TARGET_RUN.h5. Height is the
      unloaded height whose elastic pressure step ends at the target's gap at the shear's
      start: calibrated.prm's Height h0/(1 - p0/M) (written by gouge calibrate for the
      calibration's gap h0, calibration.h5 /data initial_gap) scaled by the gaps' ratio,
      the material being the same. The top displacement is the target's strain times its
      gap; the cells across the gap grow with it (the calibration's nodal spacing is kept).
      The lengths must agree; `gouge compare` refuses cells of different length.
  transfer_table.py peak-window RUN.h5
      prints the strain window lo:hi of +-0.1 around the largest mean mu* of 0.02 bins.
  transfer_table.py table DIR [--wall-time S] [--dem-wall-time S]
      DIR/transfer.csv and DIR/transfer.md from the runs and the cmp_* folders.
"""
import argparse
import csv
import math
import os
import re
import sys

import numpy as np

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "python"))
import gouge  # noqa: E402
from gouge import text  # noqa: E402


def prm_value(text, name):
    m = re.search(r"^\s*set\s+" + re.escape(name) + r"\s*=\s*(\S+)", text, re.M)
    if not m:
        sys.exit(f"transfer_table.py: the scene has no entry '{name}'")
    return m.group(1)


def set_value(text, name, value):
    return re.sub(r"^(\s*set\s+" + re.escape(name) + r"\s*=\s*)\S+", lambda m: m.group(1) + str(value), text,
                  count=1, flags=re.M)


def read(reader, path):
    """The file by its reader, or the script stops naming what is wrong with it."""
    try:
        return reader(path)
    except gouge.FormatError as e:
        sys.exit(f"transfer_table.py: {e}")


def shear(run, name):
    return run.series(name, gouge.Stage.SHEAR)


def shear_start(run_path):
    """The gap at the shear's start and the run's last shear strain."""
    run = read(gouge.read_run, run_path)
    if not run.rows(gouge.Stage.SHEAR).any():
        sys.exit(f"transfer_table.py: {run_path} has no shear stage")
    gap = (shear(run, "plate_top_y") - shear(run, "plate_bottom_y"))[0]
    strain = shear(run, "shear_strain")[-1]
    return float(gap), float(strain)


def scene(cal_dir, target, strain_margin=1.0):
    """calibrated.prm for the cell of the run `target`: its gap, its strain times
    `strain_margin` (above 1 where gouge compare must find the FE run past the DEM's last
    snapshot: the FE's strain is over the layer under p0, a shade above the DEM's gap)."""
    text = open(os.path.join(cal_dir, "calibrated.prm")).read()
    calibration = read(gouge.read_calibration, os.path.join(cal_dir, "calibration.h5"))
    calibrated_gap = float(calibration["data"].attrs["initial_gap"])
    height0 = float(prm_value(text, "Height"))
    cells0 = int(prm_value(text, "Cells y"))
    gap, strain = shear_start(target)
    height = height0 * gap / calibrated_gap
    text = set_value(text, "Height", f"{height:.10g}")
    text = set_value(text, "Final top displacement", f"{strain_margin * strain * gap:.10g}")
    text = set_value(text, "Cells y", max(cells0, math.ceil(cells0 * height / height0)))
    text = text.replace("# Run: gouge fe calibrated.prm", f"# For the cell of {target} (gap {gap:.6g} at the shear's start).\n# Run: gouge fe")
    sys.stdout.write(text)


def peak_window(run_path):
    run = read(gouge.read_run, run_path)
    g, mu = shear(run, "shear_strain"), shear(run, "mu_eff")
    # the peak of the strain-binned mean (bins of 0.02), not of one noisy sample
    edges = np.arange(0, g.max() + 0.02, 0.02)
    idx = np.digitize(g, edges)
    means = [mu[idx == k].mean() if np.any(idx == k) else -np.inf for k in range(1, len(edges))]
    k = int(np.argmax(means))
    centre = 0.5 * (edges[k] + edges[k + 1])
    print(f"{max(0.0, centre - 0.1):.4f}:{centre + 0.1:.4f}")


# The table's rows: the folder of a comparison and its label.
CASES = [
    ("cmp_quick", "quick cell (calibrated on itself)"),
    ("cmp_tall", "tall cell, 2x the disks (predicted)"),
    ("cmp_dense_peak", "dense preparation, around its peak (predicted)"),
    ("cmp_dense", "dense preparation, steady (predicted)"),
    ("cmp_dense_self_peak", "dense preparation, around its peak (calibrated on itself)"),
]
WIDTHS = ["erf_fit", "interquantile", "integral", "fwhm"]


def run_facts(path):
    run = read(gouge.read_run, path)
    s = run["summary"].attrs
    g, mu = shear(run, "shear_strain"), shear(run, "mu_eff")
    gap = shear(run, "plate_top_y") - shear(run, "plate_bottom_y")
    early = g <= 0.2
    probe = run.probe
    return {
        "disks": int(s["disks"]), "relaxed": int(s["relaxed"]), "mu_s": float(s["mu_s"]),
        "mu_s_err": float(s["mu_s_err"]), "gap0": float(gap[0]), "gap_end": float(gap[-1]),
        "early_mu": float(mu[early].mean()), "early_mu_max": float(mu[early].max()),
        "G": float(probe["shear_modulus"]) if probe is not None else float("nan"),
        "G_err": float(probe["shear_modulus_err"]) if probe is not None else float("nan"),
        "nu": float(probe["poisson_ratio"]) if probe is not None else float("nan"),
        "status": run.status,
    }


def compare_facts(folder):
    f = read(gouge.read_compare, os.path.join(folder, "compare.h5"))
    bands = f["band_widths"].attrs if "band_widths" in f else {}
    verdict = tuple(text(bands.get(k, "")) for k in ("dem_verdict", "fe_verdict"))
    window = (float(f.attrs["window_strain_lo"]), float(f.attrs["window_strain_hi"]))
    grain = float(f.attrs["grain_diameter"])
    # The start of the shear, where a dense packing peaks: mean z of mu* over gamma <= 0.2.
    c = f["strain_curves"]
    z = (c["fe_mu"] - c["dem_mu"]) / c["dem_mu_error"]
    early = (c["fe_strain"] <= 0.2) & np.isfinite(z)
    early_z = float(np.mean(z[early])) if early.any() else float("nan")
    rows = {}
    with open(os.path.join(folder, "compare.csv")) as c:
        for r in csv.DictReader(c):
            rows[(r["section"], r["quantity"])] = r
    return verdict, window, grain, early_z, rows


def num(v):
    try:
        x = float(v)
    except (TypeError, ValueError):
        return "–"
    return "–" if not math.isfinite(x) else f"{x:.3g}"


def calibration_failures(out, run):
    """Why RUN's calibration is a failed fit (calibration.h5 'failures'); '' when it is not."""
    path = os.path.join(out, run, "calibration", "calibration.h5")
    if not os.path.exists(path):
        return ""
    a = read(gouge.read_calibration, path).attrs.get("failures", "")
    return text(a).replace("\n", "; ").replace("|", "/")


def table(out, wall, dem_wall):
    lines, records = [], []
    runs = {name: run_facts(os.path.join(out, name, "run.h5")) for name in ("quick", "tall", "dense")}
    lines.append("| DEM run | disks | relaxed | gap at shear start → end | G (probe) | ν | μ* over γ ≤ 0.2: mean, largest sample | μ_s |")
    lines.append("|---|---|---|---|---|---|---|---|")
    for name, r in runs.items():
        lines.append(f"| {name} | {r['disks']} | {'yes' if r['relaxed'] else 'no'} | {r['gap0']:.2f} → {r['gap_end']:.2f} | "
                     f"{r['G']:.4g} ± {r['G_err']:.1g} | {r['nu']:.3f} | {r['early_mu']:.3f}, {r['early_mu_max']:.3f} | "
                     f"{r['mu_s']:.4f} ± {r['mu_s_err']:.4f} |")
        for key in ("disks", "relaxed", "gap0", "gap_end", "G", "G_err", "nu", "early_mu", "early_mu_max", "mu_s", "mu_s_err"):
            records.append({"case": name, "quantity": key, "dem": r[key], "dem_lo": "", "dem_hi": "", "fe": ""})
    lines.append("")
    lines.append("Band widths in R0 (DEM with its 68 % bootstrap interval; FE observed through the same operator), "
                 "RMS z of the FE against the DEM:")
    lines.append("")
    lines.append("| case | window γ | " + " | ".join(f"{w} DEM [68 %] / FE" for w in WIDTHS)
                 + " | RMS z μ* | mean z μ*, γ ≤ 0.2 | RMS z h | RMS z velocity | verdicts DEM / FE |")
    lines.append("|---|---|" + "---|" * len(WIDTHS) + "---|---|---|---|---|")
    for folder, label in CASES:
        path = os.path.join(out, folder)
        if not os.path.exists(os.path.join(path, "compare.h5")):
            failures = calibration_failures(out, "dense" if folder == "cmp_dense_self_peak" else "quick")
            if failures:
                lines.append(f"| {label} | – | no model: its calibration is a failed fit (exit 3): {failures} |")
                records.append({"case": folder, "quantity": "calibration_failed", "dem": "", "dem_lo": "", "dem_hi": "",
                                "fe": failures})
            continue
        verdict, window, grain, early_z, rows = compare_facts(path)
        cells = []
        for w in WIDTHS:
            r = rows.get(("band_width", w))
            if r is None:
                cells.append("–")
                continue
            cells.append(f"{num(r['dem'])} [{num(r['dem_lo'])}, {num(r['dem_hi'])}] / {num(r['fe'])}")
            records.append({"case": folder, "quantity": "band_width_" + w, "dem": r["dem"], "dem_lo": r["dem_lo"],
                            "dem_hi": r["dem_hi"], "fe": r["fe"]})
        z = {}
        for q in ("mu", "h", "velocity"):
            r = rows.get(("discrepancy_rms_z", q))
            z[q] = r["fe"] if r else "nan"
            records.append({"case": folder, "quantity": "rms_z_" + q, "dem": "", "dem_lo": "", "dem_hi": "", "fe": z[q]})
        lines.append(f"| {label} | {window[0]:.2f}–{window[1]:.2f} | " + " | ".join(cells)
                     + f" | {num(z['mu'])} | {num(early_z)} | {num(z['h'])} | {num(z['velocity'])} | {verdict[0]} / {verdict[1]} |")
        records.append({"case": folder, "quantity": "mean_z_mu_early", "dem": "", "dem_lo": "", "dem_hi": "", "fe": early_z})
    lines.append("")
    if wall is not None:
        lines.append(f"Wall time: {wall} s ({dem_wall} s of it the DEM runs).")
    with open(os.path.join(out, "transfer.md"), "w") as f:
        f.write("\n".join(lines) + "\n")
    with open(os.path.join(out, "transfer.csv"), "w", newline="") as f:
        w = csv.DictWriter(f, fieldnames=["case", "quantity", "dem", "dem_lo", "dem_hi", "fe"])
        w.writeheader()
        w.writerows(records)
    print("\n".join(lines))


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    sub = ap.add_subparsers(dest="what", required=True)
    s = sub.add_parser("scene")
    s.add_argument("calibration")
    s.add_argument("target")
    s.add_argument("--strain-margin", type=float, default=1.0,
                   help="the FE run's strain as a multiple of the target's [1]")
    w = sub.add_parser("peak-window")
    w.add_argument("run")
    t = sub.add_parser("table")
    t.add_argument("output")
    t.add_argument("--wall-time", type=int)
    t.add_argument("--dem-wall-time", type=int)
    a = ap.parse_args()
    if a.what == "scene":
        scene(a.calibration, a.target, a.strain_margin)
    elif a.what == "peak-window":
        peak_window(a.run)
    else:
        table(a.output, a.wall_time, a.dem_wall_time)


if __name__ == "__main__":
    main()
