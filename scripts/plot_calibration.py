#!/usr/bin/python3
"""The DEM data of a calibration with the fitted model over them (calibration.h5).

usage: /usr/bin/python3 scripts/plot_calibration.py CALIBRATION.h5 [--output PNG]

Panels: mu*(gamma) and the gap change h(gamma) - h(0) (DEM bins with one standard error,
the column at the calibrated set as a line); for each profile window the velocity
u_x / v0, the spin and the Cosserat rotation per unit shear rate against y (DEM with
its band, the model observed through the same kernel as dots-and-line); and the
profile-likelihood curves of the internal length and the softening modulus.
Default output: calibration.png beside CALIBRATION.h5.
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
from gouge import text  # noqa: E402


def main():
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("calibration", help="calibration.h5 written by gouge calibrate")
    parser.add_argument("--output", help="PNG file (default: calibration.png beside the input)")
    args = parser.parse_args()
    output = args.output or os.path.join(os.path.dirname(os.path.abspath(args.calibration)), "calibration.png")
    try:
        f = gouge.read_calibration(args.calibration)
    except gouge.FormatError as e:
        sys.exit(f"plot_calibration.py: {e}")
    d, m = f["data"], f["model"]
    windows = sorted(k for k in d.keys() if k.startswith("profile_"))
    profiled = [k for k in f["parameters"].keys() if "profile_values" in f["parameters"][k]]
    columns = 2 + 3 * len(windows) + len(profiled)
    cols = min(columns, 4)
    rows = (columns + cols - 1) // cols
    fig, axes = plt.subplots(rows, cols, figsize=(4.2 * cols, 3.4 * rows), squeeze=False)
    panels = iter(axes.flat)

    ax = next(panels)
    ax.errorbar(d["mu_strain"][:], d["mu"][:], yerr=d["mu_err"][:], fmt=".", ms=3, lw=0.6, label="DEM")
    ax.plot(m["strain"][:], m["mu"][:], "-", color="C3", label="column")
    ax.set(xlabel="shear strain γ", ylabel="μ*", title="μ*(γ)")
    ax.legend(fontsize=7)
    ax = next(panels)
    ax.errorbar(d["dilation_strain"][:], d["dilation"][:], yerr=d["dilation_err"][:], fmt=".", ms=3, lw=0.6)
    ax.plot(m["strain"][:], m["dilation"][:], "-", color="C3")
    ax.set(xlabel="shear strain γ", ylabel="h − h(0)", title="gap change")

    names = [("velocity", "u_x / v0"), ("spin", "ω / γ̇"), ("cosserat_rotation", "(ω − Ω) / γ̇")]
    for w in windows:
        data, model = d[w], m[w] if w in m else None
        label = f"γ {data.attrs['strain_from']:.2f}–{data.attrs['strain_to']:.2f}"
        for name, axis in names:
            ax = next(panels)
            y, v, e = data["y"][:], data[name][:], data[name + "_err"][:]
            ax.fill_betweenx(y, v - e, v + e, alpha=0.3, color="C0")
            ax.plot(v, y, ".", ms=3, color="C0", label="DEM")
            if model is not None:
                ax.plot(model[name][:], model["y"][:], "o-", ms=2, color="C3", lw=0.8, label="column, observed")
            ax.set(xlabel=axis, ylabel="y", title=f"{name} ({label})")
            ax.legend(fontsize=7)
    for name in profiled:
        g = f["parameters"][name]
        ax = next(panels)
        chi2 = g["profile_chi2"][:]
        ax.plot(g["profile_values"][:], chi2 - np.nanmin(chi2), "o-")
        ax.axhline(float(f.attrs["birge_ratio"]) ** 2, ls="--", color="grey", lw=0.8)
        ax.set(xlabel=f"{name} [{text(g.attrs['unit'])}]", ylabel="Δχ²", title=f"profile likelihood: {name}")
    for ax in panels:
        ax.axis("off")
    fig.suptitle(f"calibration: χ² {float(f.attrs['chi2']):.4g} over {int(f.attrs['residual_count'])} residuals")
    fig.tight_layout()
    fig.savefig(output, dpi=110)
    print(f"plot_calibration: wrote {output}")


if __name__ == "__main__":
    main()
