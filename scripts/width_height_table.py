#!/usr/bin/python3
"""The table of scripts/width_height_study.sh: per cell (disks, seed), its gap H and the
DEM's and the FE's band widths by each definition (compare.h5 /band_widths, in R0), with
the verdicts; then, per height, the mean over the seeds and the widths' growth against
H's. Writes OUT/width_height.csv and OUT/width_height.md and prints the latter.

usage: width_height_table.py OUT --disks N... --seeds S...
"""
import argparse
import csv
import math
import os
import sys

import numpy as np

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "python"))
import gouge  # noqa: E402

DEFINITIONS = ("integral", "fwhm", "erf_fit")


def cell_row(out, disks, seed):
    run = os.path.join(out, f"n{disks}_s{seed}")
    row = {"disks": disks, "seed": seed}
    c_path = os.path.join(run, "compare", "compare.h5")
    if not os.path.exists(c_path):
        row["status"] = "no comparison (see the fe log)"
        return row
    c = gouge.read_compare(c_path)
    bw = c["band_widths"]
    row["status"] = "compared"
    row["gap"] = c.attrs.get("dem_gap", math.nan)
    row["dem_localised"] = int(bw.attrs.get("dem_localised", 0))
    row["fe_localised"] = int(bw.attrs.get("fe_localised", 0))
    for d in DEFINITIONS:
        a = bw.groups[d].attrs
        row[f"dem_{d}"], row[f"dem_{d}_lo"], row[f"dem_{d}_hi"], row[f"fe_{d}"] = (
            a["dem"], a["dem_lo"], a["dem_hi"], a["fe"])
    return row


def growth(rows, key):
    """Slope of ln(width) against ln(H) over the cells: 1 when widths scale with H, 0 when
    they stay at a material length."""
    pts = [(math.log(r["gap"]), math.log(r[key])) for r in rows
           if r.get("status") == "compared" and r.get(key, 0) > 0 and math.isfinite(r[key])]
    if len({round(x, 6) for x, _ in pts}) < 2:
        return math.nan
    x, y = np.array(pts).T
    return float(np.polyfit(x, y, 1)[0])


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("out")
    ap.add_argument("--disks", nargs="+", type=int, required=True)
    ap.add_argument("--seeds", nargs="+", type=int, required=True)
    a = ap.parse_args()
    rows = [cell_row(a.out, n, s) for n in a.disks for s in a.seeds]
    keys = sorted({k for r in rows for k in r}, key=lambda k: (k not in ("disks", "seed", "status", "gap"), k))
    with open(os.path.join(a.out, "width_height.csv"), "w", newline="") as f:
        w = csv.DictWriter(f, fieldnames=keys)
        w.writeheader()
        w.writerows(rows)
    lines = ["| disks | seed | gap H | DEM integral (68 %) | FE integral | DEM FWHM | FE FWHM | DEM / FE localised |",
             "|---|---|---|---|---|---|---|---|"]
    for r in rows:
        if r["status"] != "compared":
            lines.append(f"| {r['disks']} | {r['seed']} | – | {r['status']} | | | | |")
            continue
        lines.append(f"| {r['disks']} | {r['seed']} | {r['gap']:.1f} | {r['dem_integral']:.2f} "
                     f"[{r['dem_integral_lo']:.2f}, {r['dem_integral_hi']:.2f}] | {r['fe_integral']:.2f} | "
                     f"{r['dem_fwhm']:.2f} | {r['fe_fwhm']:.2f} | {'yes' if r['dem_localised'] else 'no'} / "
                     f"{'yes' if r['fe_localised'] else 'no'} |")
    lines += ["", "Growth of the width with the gap, d ln(width) / d ln(H) over every cell (1: the width scales "
              "with H; 0: it stays at a material length):", ""]
    for d in DEFINITIONS:
        lines.append(f"- {d}: DEM {growth(rows, 'dem_' + d):.2f}, FE {growth(rows, 'fe_' + d):.2f}")
    text = "\n".join(lines) + "\n"
    with open(os.path.join(a.out, "width_height.md"), "w") as f:
        f.write(text)
    print(text)


if __name__ == "__main__":
    main()
