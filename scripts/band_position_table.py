#!/usr/bin/python3
"""The table of scripts/band_position_study.sh: per dense cell (disks, seed), where the
DEM's band is around its peak of mu* and where the calibrated FE layer puts it, started at
the packing's own void-ratio profile and, as the control, at its mean e0 everywhere. Band
positions as y/h of the gap (0 at the bottom plate): the erf fit's centre and the bin of the
largest shear rate (compare.h5 /band_widths); the packing's loosest level (the largest e of
the calibration's initial profile inside the held boundary layers). "within" compares the
FE's largest-rate level with the DEM's, against the DEM's FWHM (the band's own width).
Writes OUT/band_position.csv and OUT/band_position.md and prints the latter.

usage: band_position_table.py OUT --cells N:SEED ...
"""
import argparse
import math
import os
import sys

import numpy as np

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "python"))
sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import gouge  # noqa: E402
from table_csv import write_csv  # noqa: E402


def fraction(y, bottom, gap):
    return (y - bottom) / gap if math.isfinite(y) else math.nan


def cell_row(out, disks, seed):
    run = os.path.join(out, f"n{disks}_s{seed}")
    row = {"disks": disks, "seed": seed}
    cal_path = os.path.join(run, "calibration", "calibration.h5")
    if not os.path.exists(cal_path):
        row["status"] = "no calibration (see calibration.log)"
        return row
    cal = gouge.read_calibration(cal_path)
    row["law"] = gouge.text(cal.attrs["law"])
    row["birge"] = float(cal.attrs["birge_ratio"])
    window = cal["data"].groups["profile_0"].attrs
    bottom, gap = window["mid_plane"] - 0.5 * window["gap"], float(window["gap"])
    row["gap"] = gap
    row["window"] = f"{window['strain_from']:.3f}:{window['strain_to']:.3f}"
    f = np.asarray(cal["data"]["initial_profile_fraction"], dtype=float)
    e = np.asarray(cal["data"]["initial_profile_void_ratio"], dtype=float)
    if len(f):
        k = int(np.argmax(e))  # the held ends repeat their inner edges' values: the first such level
        row["loosest"] = float(f[k])
        row["loosest_excess"] = float(e[k] - e.mean())
    for name, folder in (("fe", "compare_peak"), ("uniform", "compare_uniform")):
        path = os.path.join(run, folder, "compare.h5")
        if not os.path.exists(path):
            continue
        bw = gouge.read_compare(path)["band_widths"]
        a = bw.attrs
        if name == "fe":
            row["dem_localised"] = int(a["dem_localised"])
            row["dem_centre"] = fraction(float(a["dem_centre"]), bottom, gap)
            row["dem_peak"] = fraction(float(a["dem_peak_rate_y"]), bottom, gap)
            row["dem_fwhm"] = float(bw.groups["fwhm"].attrs["dem"])
        row[f"{name}_localised"] = int(a["fe_localised"])
        row[f"{name}_centre"] = fraction(float(a["fe_centre"]), bottom, gap)
        row[f"{name}_peak"] = fraction(float(a["fe_peak_rate_y"]), bottom, gap)
        row[f"{name}_fwhm"] = float(bw.groups["fwhm"].attrs["fe"])
    if "dem_peak" in row and "fe_peak" in row:
        row["fe_offset"] = abs(row["fe_peak"] - row["dem_peak"]) * gap
        row["fe_within"] = int(row["fe_offset"] <= row["dem_fwhm"])
    if "dem_peak" in row and "uniform_peak" in row:
        row["uniform_offset"] = abs(row["uniform_peak"] - row["dem_peak"]) * gap
        row["uniform_within"] = int(row["uniform_offset"] <= row["dem_fwhm"])
    row["status"] = "compared" if "fe_peak" in row else "calibrated, not compared"
    return row


def cell(value, fmt=".2f"):
    return "–" if value is None or (isinstance(value, float) and not math.isfinite(value)) else format(value, fmt)


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("out")
    ap.add_argument("--cells", nargs="+", required=True)
    a = ap.parse_args()
    rows = [cell_row(a.out, *(int(x) for x in c.split(":"))) for c in a.cells]
    write_csv(os.path.join(a.out, "band_position.csv"), rows,
              "bash scripts/band_position_study.sh (scripts/band_position_table.py)", digits=6)
    lines = ["| disks | seed | gap | law (Birge) | peak window γ | loosest level | DEM band: centre, largest rate, "
             "FWHM (localised) | FE from the profile: centre, largest rate (offset R0) | FE from e0: centre, "
             "largest rate (offset R0) |",
             "|---|---|---|---|---|---|---|---|---|"]
    for r in rows:
        if r["status"] != "compared":
            lines.append(f"| {r['disks']} | {r['seed']} | – | {r['status']} | | | | | |")
            continue
        g = r.get
        lines.append(
            f"| {r['disks']} | {r['seed']} | {r['gap']:.1f} | {r['law']} ({r['birge']:.2f}) | {r['window']} | "
            f"{cell(g('loosest'))} | {cell(g('dem_centre'))}, {cell(g('dem_peak'))}, {cell(g('dem_fwhm'), '.1f')} "
            f"({'yes' if g('dem_localised') else 'no'}) | {cell(g('fe_centre'))}, {cell(g('fe_peak'))} "
            f"({cell(g('fe_offset'), '.1f')}{', within' if g('fe_within') else ''}) | {cell(g('uniform_centre'))}, "
            f"{cell(g('uniform_peak'))} ({cell(g('uniform_offset'), '.1f')}{', within' if g('uniform_within') else ''}) |")
    text = "\n".join(lines) + "\n"
    with open(os.path.join(a.out, "band_position.md"), "w") as f:
        f.write(text)
    sys.stdout.write(text)


if __name__ == "__main__":
    main()
