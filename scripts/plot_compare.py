#!/usr/bin/python3
"""The FE layer against the coarse-grained DEM, from a `gouge compare` output (compare.h5).

usage: /usr/bin/python3 scripts/plot_compare.py COMPARE.h5 [--output PNG]

Seven panels: mu*(gamma) and h(gamma) (the DEM's series, its means over the FE steps with
one standard error, the FE's steps), then against height y the velocity u_x/V, the shear
rate, the spin, the Cosserat rotation W (rates over V/H) and the stresses sigma/p0
(compression positive, sigma_yx and sigma_yy): the DEM with a band of one standard
error, the FE observed through the same kernel, window and bins over it. The DEM's walls
and the bulk (where the discrepancy is taken) are marked. Default output: compare.png
beside COMPARE.h5. Layout of the file: docs/data-format-compare.md.
"""
import argparse
import os
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "python"))
import gouge  # noqa: E402


def main():
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("compare", help="compare.h5 written by gouge compare")
    parser.add_argument("--output", help="PNG file (default: compare.png beside COMPARE.h5)")
    args = parser.parse_args()
    output = args.output or os.path.join(os.path.dirname(os.path.abspath(args.compare)), "compare.png")

    try:
        f = gouge.read_compare(args.compare)
    except gouge.FormatError as e:
        sys.exit(f"plot_compare.py: {e}")
    y = f["profile/y"]
    layer = f["profile/layer"].astype(bool)
    bulk = f["profile/bulk"].astype(bool)
    names = ["velocity", "shear_rate", "spin", "cosserat_rotation", "stress_yx", "stress_yy"]
    prof = {n: {k: f["profile"][n][k] for k in ("dem", "dem_error", "fe_observed")} for n in names}
    rms = {n: float(f["profile"][n]["discrepancy"].attrs["rms_z"]) for n in names}
    c = f["strain_curves"]
    curves = c.datasets
    rms_mu = float(c["discrepancy_mu"].attrs["rms_z"])
    rms_h = float(c["discrepancy_h"].attrs["rms_z"])
    wall_lo, wall_hi = float(f.attrs["dem_wall_bottom"]), float(f.attrs["dem_wall_top"])
    window = (float(f.attrs["window_strain_lo"]), float(f.attrs["window_strain_hi"]))
    widths = {k: (float(f["band_widths"][k].attrs["dem"]), float(f["band_widths"][k].attrs["fe"]))
              for k in ("erf_fit", "fwhm")}

    fig, axes = plt.subplots(1, 8, figsize=(26, 5.2))
    # mu*(gamma), h(gamma)
    for ax, key, label, d in ((axes[0], "mu", r"$\mu^*$", rms_mu), (axes[1], "h", "$h$", rms_h)):
        ax.plot(curves["dem_series_strain"], curves[f"dem_series_{key}"], color="0.75", lw=0.6, label="DEM samples")
        m, e = curves[f"dem_{key}"], curves[f"dem_{key}_error"]
        ok = np.isfinite(m)
        ax.fill_between(curves["fe_strain"][ok], (m - e)[ok], (m + e)[ok], color="C0", alpha=0.3)
        ax.plot(curves["fe_strain"][ok], m[ok], color="C0", label="DEM, mean per FE step")
        ax.plot(curves["fe_strain"], curves[f"fe_{key}"], color="C3", lw=1.5, label="FE")
        ax.axvspan(*window, color="C2", alpha=0.08, label="window")
        ax.set_xlabel(r"shear strain $\gamma$")
        ax.set_title(f"{label}($\\gamma$), RMS z = {d:.3g}")
        ax.legend(fontsize=7)
    panels = [
        ("velocity", r"$u_x / V$"),
        ("shear_rate", r"$\partial_y u_x / (V/H)$"),
        ("spin", r"spin $/ (V/H)$"),
        ("cosserat_rotation", r"$W = \dot\omega - \dot\Omega$, $/(V/H)$"),
        ("stress_yx", r"$\sigma_{yx}/p_0$ (compr. +)"),
        ("stress_yy", r"$\sigma_{yy}/p_0$ (compr. +)"),
    ]
    for ax, (name, title) in zip(axes[2:], panels):
        p = prof[name]
        sel = layer & np.isfinite(p["dem"])
        ax.fill_betweenx(y[sel], (p["dem"] - p["dem_error"])[sel], (p["dem"] + p["dem_error"])[sel], color="C0",
                         alpha=0.3)
        ax.plot(p["dem"][sel], y[sel], color="C0", label="DEM (CG, window mean)")
        ax.plot(p["fe_observed"][sel], y[sel], color="C3", lw=1.5, label="FE observed")
        for w in (wall_lo, wall_hi):
            ax.axhline(w, color="k", lw=0.8)
        yb = y[bulk]
        if yb.size:
            ax.axhspan(yb[0], yb[-1], color="C2", alpha=0.06)
        ax.set_title(f"{title}\nRMS z = {rms[name]:.3g} (bulk)", fontsize=9)
        ax.set_ylabel("y")
        if name == "velocity":
            ax.text(0.02, 0.02, "erf width DEM %.3g, FE %.3g\nFWHM DEM %.3g, FE %.3g"
                    % (widths["erf_fit"] + widths["fwhm"]), transform=ax.transAxes, fontsize=7)
            ax.legend(fontsize=7, loc="upper left")
    fig.tight_layout()
    fig.savefig(output, dpi=110)
    print(output)


if __name__ == "__main__":
    main()
