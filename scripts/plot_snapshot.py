#!/usr/bin/python3
"""Pictures of one snapshot of a DEM run (run.h5), like the paper's figures:

  SNAP_contacts.png      contacts coloured by dislocation V_dis and by rolling V_roll
                         (Fig. "slid_roll" (c), (d)), over the disks coloured by their
                         mean Cosserat rotation
  SNAP_displacement.png  displacement since the previous snapshot (Fig. "dfield": over a
                         short strain interval the blocks and vortices show)

usage: plot_snapshot.py RUN.h5 [SNAPSHOT_INDEX (default: last)] [OUT_PREFIX]
"""
import os
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt
import numpy as np
from matplotlib.collections import EllipseCollection, LineCollection

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "python"))
import gouge  # noqa: E402


def load(path, index):
    try:
        run = gouge.read_run(path)
    except gouge.FormatError as e:
        sys.exit(f"plot_snapshot.py: {e}")
    names = run.snapshot_names()
    if not names:
        sys.exit(f"{path}: no snapshots")
    k = range(len(names))[index]
    g = run.snapshot(k)
    snap = {"name": names[k], **g.attrs}
    for key, v in g["particles"].datasets.items():
        snap[key] = v
    for key, v in g["contacts"].datasets.items():
        snap["contact_" + key] = v
    snap["L"] = run["timeseries"].attrs["cell_length"]
    snap["previous_displacement"] = None
    if k > 0:
        previous = run.snapshot(k - 1)
        if previous.attrs["stage"] == int(gouge.Stage.SHEAR):
            snap["previous_displacement"] = previous["particles/displacement"]
            snap["previous_strain"] = previous.attrs["shear_strain"]
    return snap


def contact_segments(s):
    pos, pair, L = s["position"], s["contact_pair"], s["L"]
    a = pos[pair[:, 0]]
    b = pos[pair[:, 1]].copy()
    dx = b[:, 0] - a[:, 0]
    b[:, 0] -= L * np.round(dx / L)  # draw across the seam to the image
    return np.stack([a, b], axis=1)


def disks(ax, s, colors=None, cmap="coolwarm", vmax=None):
    d = 2 * s["radius"]
    coll = EllipseCollection(d, d, np.zeros_like(d), units="xy", offsets=s["position"],
                             transOffset=ax.transData, edgecolors="0.6", linewidths=0.2)
    if colors is None:
        coll.set_facecolor("0.92")
    else:
        coll.set_array(colors)
        coll.set_cmap(cmap)
        coll.set_clim(-vmax, vmax)
    ax.add_collection(coll)
    ax.set_xlim(0, s["L"])
    ax.set_ylim(s["position"][:, 1].min() - 2, s["position"][:, 1].max() + 2)
    ax.set_aspect("equal")
    return coll


def symmetric_limit(v):
    m = np.percentile(np.abs(v), 98) if len(v) else 1.0
    return m if m > 0 else 1.0


def main():
    if len(sys.argv) < 2:
        sys.exit(__doc__)
    path = sys.argv[1]
    index = int(sys.argv[2]) if len(sys.argv) > 2 else -1
    s = load(path, index)
    prefix = sys.argv[3] if len(sys.argv) > 3 else path.rsplit(".", 1)[0] + f"_snapshot{s['name']}"
    title = f"snapshot {s['name']}: shear strain {s['shear_strain']:.3f}"

    if "contact_dislocation" in s:
        fig, axes = plt.subplots(1, 2, figsize=(13, 6.5))
        segs = contact_segments(s)
        for ax, key, label in ((axes[0], "contact_dislocation", r"dislocation $V_{dis}$"),
                               (axes[1], "contact_rolling", r"rolling $V_{roll}$")):
            w = s["cosserat_rotation"]
            disks(ax, s, w, cmap="PuOr", vmax=symmetric_limit(w))
            v = s[key]
            vmax = symmetric_limit(np.concatenate([s["contact_dislocation"], s["contact_rolling"]]))
            lc = LineCollection(segs, cmap="coolwarm", linewidths=1.0 + 2.5 * np.minimum(np.abs(v) / vmax, 1))
            lc.set_array(v)
            lc.set_clim(-vmax, vmax)
            ax.add_collection(lc)
            fig.colorbar(lc, ax=ax, shrink=0.6, label=label)
            ax.set_title(label)
        fig.suptitle(title + " — disks: mean Cosserat rotation W", fontsize=10)
        fig.tight_layout()
        fig.savefig(prefix + "_contacts.png", dpi=130)
        plt.close(fig)
        print(prefix + "_contacts.png")

    fig, ax = plt.subplots(figsize=(7, 7))
    disks(ax, s)
    free = s["kind"] == 0
    d = s["displacement"]
    since = "since the start of the shear"
    if s["previous_displacement"] is not None:
        d = d - s["previous_displacement"]
        since = f"since shear strain {s['previous_strain']:.3f}"
    p, d = s["position"][free], d[free]
    longest = max(np.hypot(d[:, 0], d[:, 1]).max(), 1e-30)
    q = ax.quiver(p[:, 0], p[:, 1], d[:, 0], d[:, 1], np.hypot(d[:, 0], d[:, 1]), cmap="viridis",
                  angles="xy", scale_units="xy", scale=longest / 3.0, width=0.003)
    fig.colorbar(q, ax=ax, shrink=0.7, label="|displacement| " + since)
    ax.set_title(title + " — displacement " + since, fontsize=9)
    fig.tight_layout()
    fig.savefig(prefix + "_displacement.png", dpi=130)
    print(prefix + "_displacement.png")


if __name__ == "__main__":
    main()
