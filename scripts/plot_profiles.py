#!/usr/bin/python3
"""Profiles across the layer from a `gouge cg` output (fields.h5, group /profile).

usage: /usr/bin/python3 scripts/plot_profiles.py FIELDS.h5 [--output PNG]

Six panels against height y: velocity u_x, spin and continuum rotation, Cosserat rotation
W = omega - Omega (with its homothetic and antithetic contact parts), shear stress
-sigma_yx, normal stress sigma_yy (compression positive), and solid fraction; each
curve with a band of one standard error where the file has /profile_error.
Default output: profiles.png beside FIELDS.h5.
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
    parser.add_argument("fields", help="fields.h5 written by gouge cg")
    parser.add_argument("--output", help="PNG file (default: profiles.png beside FIELDS.h5)")
    args = parser.parse_args()
    output = args.output or os.path.join(os.path.dirname(os.path.abspath(args.fields)), "profiles.png")

    try:
        f = gouge.read_fields(args.fields)
    except gouge.FormatError as e:
        sys.exit(f"plot_profiles.py: {e}")
    p = f["profile"]
    y = p["y"]
    kernel = gouge.text(f.attrs["kernel"])
    width = float(f.attrs["width"])
    snapshots = len(f["window/source_index"])
    names = ("velocity_x", "spin", "continuum_rotation", "cosserat_rotation", "cosserat_rotation_homothetic",
             "cosserat_rotation_antithetic", "stress_yx", "stress_yy", "solid_fraction", "density")
    missing = [n for n in names if n not in p]
    if missing:
        sys.exit(f"{args.fields} lacks {', '.join(missing)} (made with gouge cg --fields); rerun gouge cg "
                 f"with --fields {','.join(names)} or without --fields")
    fields = {n: p[n] for n in names}
    errors = {n: f["profile_error"][n] for n in fields} if "profile_error" in f else {}

    # Only where there is material (the layer between the plates' disks, padded).
    inside = np.isfinite(fields["velocity_x"]) & (fields["solid_fraction"] > 0.05)
    fig, axes = plt.subplots(1, 6, figsize=(18, 5), sharey=True)
    panels = [
        ("velocity $u_x$", [("velocity_x", "$u_x$")]),
        ("rotation rates", [("spin", r"spin $\omega$"), ("continuum_rotation", r"continuum $\Omega$")]),
        ("Cosserat rotation", [("cosserat_rotation", r"$W=\omega-\Omega$"),
                               ("cosserat_rotation_homothetic", "$W^h$ (contacts)"),
                               ("cosserat_rotation_antithetic", "$W^a$ (contacts)")]),
        (r"shear stress $-\sigma_{yx}$", [("stress_yx", None)]),
        (r"normal stress $\sigma_{yy}$", [("stress_yy", None)]),
        (r"solid fraction $\nu$", [("solid_fraction", None)]),
    ]
    for ax, (title, curves) in zip(axes, panels):
        for name, label in curves:
            values = -fields[name] if name == "stress_yx" else fields[name]
            line, = ax.plot(np.where(inside, values, np.nan), y, label=label)
            if name in errors:  # one standard error of the time average (block bootstrap)
                e = np.where(inside, errors[name], np.nan)
                ax.fill_betweenx(y, values - e, values + e, color=line.get_color(), alpha=0.25, linewidth=0)
        ax.set_title(title)
        ax.grid(True, alpha=0.3)
        ax.ticklabel_format(axis="x", style="sci", scilimits=(-2, 3))
        if curves[0][1] is not None and len(curves) > 1:
            ax.legend(fontsize=8)
    axes[0].set_ylabel("height y")
    fig.suptitle(f"{os.path.basename(os.path.abspath(args.fields))}: kernel {kernel}, w = {width:.3g}, "
                 f"{snapshots} snapshots (time average" + (", bands: one standard error)" if errors else ")"))
    fig.tight_layout()
    fig.savefig(output, dpi=110)
    print(output)


if __name__ == "__main__":
    main()
