#!/usr/bin/python3
"""The paper's figures and its numbers beside Gouge's, from the runs of
scripts/reproduce_paper.sh (a `gouge sweep` of examples/paper_study.prm and two field
runs at mu = 0.5).

Writes into OUT: test.png, mu_mu.png, modes_mu.png, dfield.png, slid_roll.png,
quakes.png, quake_event.png; the data behind them, mu_mu.csv, modes_mu.csv, quakes.csv,
quake_event.csv; and
reproduction.md, the table of the paper's numbers against Gouge's (also comparison.csv),
each row judged by one rule, agrees(), or by the criterion its tolerance column states.
With --docs FILE the table also replaces the part of FILE between its table markers.

usage: paper_figures.py --study DIR --fields DIR --output OUT [--size DIR] [--docs FILE]
                        [--wall-time S] [--fields-wall-time S]
"""
import argparse
import collections
import csv
import functools
import math
import os
import re
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt
import numpy as np
from matplotlib.collections import LineCollection

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "python"))
import gouge  # noqa: E402
import plot_snapshot  # noqa: E402
import quakes as quake_catalogue  # noqa: E402
from plot_snapshot import contact_segments, symmetric_limit  # noqa: E402

MU, V0, ROT, SEED = ("Material/Friction coefficient", "Loading/Shear velocity", "Material/Rotation", "Cell/Seed")
MODES = (("mean_abs_rolling", "rolling", "o"), ("mean_abs_dislocation", "dislocation", "*"),
         ("mean_abs_sliding", "sliding", "x"), ("mean_abs_rigid_body", "rigid body", "D"))
BEGIN, END = "<!-- table: made by scripts/paper_figures.py -->", "<!-- end of table -->"


# ----------------------------------------------------------------------------- data

def read_run(path):
    """The run.h5 of a study's run, or the script stops naming what is wrong with it."""
    try:
        return gouge.read_run(path)
    except gouge.FormatError as e:
        sys.exit(f"paper_figures.py: {e}")


def read_study(study):
    """Rows of the sweep's summary.csv, numbers as floats, each marked `main` when its
    v0 is the first one the sweep lists for its mu (the others check the criterion)."""
    with open(os.path.join(study, "summary.csv")) as f:
        rows = list(csv.DictReader(f))
    first_v0 = {}
    out = []
    for r in rows:
        row = {"run": r["run"], "status": r["status"], "mu": float(r[MU]), "v0": float(r[V0]),
               "rotation": r[ROT].strip().lower() in ("true", "1", "yes"), "seed": int(r[SEED]),
               "dir": os.path.join(study, r["run"])}
        for k in ("mu_s", "mu_s_err", "mu_h", "mu_h_err", "energy_residual") + tuple(m[0] for m in MODES):
            row[k] = float(r[k]) if r.get(k, "") not in ("", "nan") else math.nan
        first_v0.setdefault(row["mu"], row["v0"])
        row["main"] = row["v0"] == first_v0[row["mu"]]
        row["ok"] = row["status"] == "finished"
        out.append(row)
    return out


def mean_over_seeds(rows, key, rotation, mu, v0=None):
    """Mean, standard error and count over the finished packings of one (rotation, mu), at
    its main v0 or at the v0 given."""
    v = [r[key] for r in rows if r["ok"] and r["rotation"] == rotation and r["mu"] == mu
         and (r["main"] if v0 is None else r["v0"] == v0) and not math.isnan(r[key])]
    if not v:
        return math.nan, math.nan, 0
    err = float(np.std(v, ddof=1) / math.sqrt(len(v))) if len(v) > 1 else math.nan
    return float(np.mean(v)), err, len(v)


def seed_means(rows, key, rotation):
    """(mu, mean, error, packings) of every mu that has finished packings at its main v0."""
    m = [(mu, *mean_over_seeds(rows, key, rotation, mu)) for mu in mus(rows)]
    return [x for x in m if x[3] > 0]


def plot_means(ax, means, **style):
    ax.errorbar([x[0] for x in means], [x[1] for x in means],
                yerr=[0 if math.isnan(x[2]) else x[2] for x in means], capsize=2, **style)


def mus(rows):
    return sorted({r["mu"] for r in rows})


def main_v0(rows, mu):
    return next(r["v0"] for r in rows if r["mu"] == mu and r["main"])


def disks(rows, default):
    """The cell's number of disks, from a run's used_parameters.prm (a --set may change
    the study's 400); `default` where no run has the file (synthetic studies)."""
    for r in rows:
        path = os.path.join(r["dir"], "used_parameters.prm")
        if os.path.exists(path):
            with open(path) as f:
                m = re.search(r"^\s*set Number of disks\s*=\s*(\d+)", f.read(), re.M)
            if m:
                return int(m.group(1))
    return default


def label(rotation):
    return "rotating" if rotation else "non-rotating"


# -------------------------------------------------------------------------- figures

def fig_mu_mu(rows, out, size_rows=()):
    """Fig. mu_mu: (a) mu_s, (b) mu_h against mu, the packings superposed, their mean joined;
    with `size_rows`, the runs on the paper's 1600-disk cell as a third series."""
    fig, axes = plt.subplots(2, 1, figsize=(6.5, 8), sharex=True)
    table = []
    for ax, key, name in ((axes[0], "mu_s", r"$\mu_s$"), (axes[1], "mu_h", r"$\mu_h$")):
        for rotation in sorted({r["rotation"] for r in size_rows}):
            m = seed_means(size_rows, key, rotation)
            plot_means(ax, m, color="k", marker="s", ms=4, lw=0.8,
                       label=f"{label(rotation)}, 1600 disks (the paper's cell), mean")
            for mu, mean, err, n in m:
                table.append({"quantity": key, "rotation": rotation, "mu": mu, "v0": main_v0(size_rows, mu),
                              "mean": mean, "error": err, "packings": n, "disks": disks(size_rows, 1600)})
        for rotation, color in ((True, "C0"), (False, "C3")):
            pts = [r for r in rows if r["ok"] and r["main"] and r["rotation"] == rotation]
            ax.scatter([r["mu"] for r in pts], [r[key] for r in pts], s=12, color=color, alpha=0.45,
                       label=f"{label(rotation)}, each packing")
            m = seed_means(rows, key, rotation)
            plot_means(ax, m, color=color, lw=1.2, label=f"{label(rotation)}, mean")
            for mu, mean, err, n in m:
                table.append({"quantity": key, "rotation": rotation, "mu": mu, "v0": main_v0(rows, mu),
                              "mean": mean, "error": err, "packings": n, "disks": disks(rows, 400)})
        ax.set_xscale("log")
        identity_line(ax, rows, name)
        ax.set_yscale("log" if key == "mu_h" else "linear")
        if key == "mu_s":
            ax.set_ylim(0, 1.15 * max(r["mu_s"] for r in rows if r["ok"] and r["main"]))
        ax.set_ylabel(name)
        ax.legend(fontsize=7)
    axes[0].set_title("(a) effective friction coefficient", fontsize=9)
    axes[1].set_title("(b) frictional power coefficient", fontsize=9)
    axes[1].set_xlabel(r"microscopic friction $\mu$")
    fig.tight_layout()
    fig.savefig(os.path.join(out, "mu_mu.png"), dpi=130)
    plt.close(fig)
    write_csv(os.path.join(out, "mu_mu.csv"), table)
    return table


def identity_line(ax, rows, name):
    """The dashed `name` = mu over the whole x axis: on a log x axis a straight segment
    between two points is not the line y = x, so it is drawn through a dense grid, and
    its crossing with the data can be read off the figure."""
    ax.set_xlim(min(mus(rows)) / 1.5, max(mus(rows)) * 1.5)
    grid = np.geomspace(*ax.get_xlim(), 400)
    ax.plot(grid, grid, "k--", lw=0.8, label=name + r" $= \mu$")


def v0_bands(rows):
    """(mu from, mu to, v0) of each run of consecutive mu sharing one main v0; the ends
    lie halfway (in log mu) between the neighbouring mu of different v0."""
    m = mus(rows)
    v0 = [main_v0(rows, mu) for mu in m]
    cuts = [math.sqrt(a * b) for a, b, va, vb in zip(m, m[1:], v0, v0[1:]) if va != vb]
    ends = [m[0] / 1.5] + cuts + [m[-1] * 1.5]
    bands = []
    for a, b in zip(ends, ends[1:]):
        bands.append((a, b, next(v for mu, v in zip(m, v0) if a < mu < b)))
    return bands


def mark_v0(ax, bands):
    """Dotted lines where v0 changes and each band's v0 at the top: the modes are divided
    by v0, and their jumps at those lines are the noise floor, which does not scale with it."""
    bottom, top = ax.get_ylim()
    ax.set_ylim(bottom, top * 5)  # room above the data for the labels (log y)
    for a, _, _ in bands[1:]:
        ax.axvline(a, color="0.5", ls=":", lw=0.8)
    for a, b, v0 in bands:
        ax.text(math.sqrt(a * b), 0.98, "v0 = " + np.format_float_scientific(v0, trim="-", exp_digits=1),
                transform=ax.get_xaxis_transform(), rotation=90, ha="center", va="top", fontsize=6, color="0.3",
                bbox=dict(fc="white", ec="none", alpha=0.75, pad=0.5))
    ax.plot([], [], color="0.5", ls=":", lw=0.8, label="v0 changes (each band's v0 at the top)")


def fig_modes_mu(rows, out):
    """Fig. modes_mu: mean |V| of the four contact-motion modes over v0, per packing."""
    fig, axes = plt.subplots(2, 1, figsize=(6.5, 8), sharex=True)
    table = []
    over_v0 = [dict(r, **{key: r[key] / r["v0"] for key, _, _ in MODES}) for r in rows]
    bands = v0_bands(rows)
    for ax, rotation, panel in ((axes[0], False, "(a) non-rotating"), (axes[1], True, "(b) rotating")):
        for k, (key, name, marker) in enumerate(MODES):
            if not rotation and key == "mean_abs_rolling":
                continue  # no rolling without rotation: zero by construction
            pts = [r for r in over_v0 if r["ok"] and r["main"] and r["rotation"] == rotation]
            ax.scatter([r["mu"] for r in pts], [r[key] for r in pts], marker=marker, s=14,
                       color=f"C{k}", alpha=0.5, label=name)
            m = seed_means(over_v0, key, rotation)
            ax.plot([x[0] for x in m], [x[1] for x in m], color=f"C{k}", lw=0.8)
            for mu, mean, err, n in m:
                table.append({"rotation": rotation, "mode": name, "mu": mu, "v0": main_v0(rows, mu),
                              "mean_over_v0": mean, "error": err, "packings": n})
        ax.set_xscale("log")
        ax.set_yscale("log")
        ax.set_xlim(bands[0][0], bands[-1][1])
        mark_v0(ax, bands)
        ax.set_ylabel(r"$\langle |V| \rangle / v_0$")
        ax.set_title(panel, fontsize=9)
        ax.legend(fontsize=7, loc="lower center" if rotation else "lower left")  # clear of the v0 labels at the top
    axes[1].set_xlabel(r"microscopic friction $\mu$ (v0 per $\mu$: examples/paper_study.prm, marked at the top)")
    fig.tight_layout()
    fig.savefig(os.path.join(out, "modes_mu.png"), dpi=130)
    plt.close(fig)
    write_csv(os.path.join(out, "modes_mu.csv"), table)
    return table


def fig_test(run, out):
    """Fig. test: mu*, e, h/h0, AE/a0 against t/t_c, with the catalogue's quakes marked."""
    f = read_run(run)
    t_c, h0, a0 = (f["timeseries"].attrs[k] for k in ("t_c", "h0", "a0"))
    d = {k: f.series(k, gouge.Stage.SHEAR) for k in ("time", "mu_eff", "void_ratio", "heat", "acoustic_emission")}
    quakes, series = quake_catalogue.from_run(f)
    mu_s = f["summary"].attrs["mu_s"]
    t0 = d["time"][0]
    t = (d["time"] - t0) / t_c
    fig, axes = plt.subplots(4, 1, figsize=(7, 9), sharex=True)
    axes[0].plot(t, d["mu_eff"], lw=0.6)
    axes[0].axhline(mu_s, color="k", ls="--", lw=0.8, label=rf"$\mu_s$ = {mu_s:.3f}")
    big = sorted(quakes, key=lambda q: -q["size"])[:10]
    for q in big:
        ts_ = (series["time"][q["start"]] - t0) / t_c
        for ax in axes:
            ax.axvline(ts_, color="C3", lw=0.5, alpha=0.6)
    axes[0].plot([], [], color="C3", lw=0.5, label=f"the 10 largest of {len(quakes)} quakes")
    axes[0].legend(fontsize=7, loc="lower right")
    axes[0].set_ylabel(r"(a) $\mu^* = F_t/F_n$")
    axes[1].plot(t, d["void_ratio"], lw=0.6)
    axes[1].set_ylabel("(b) void ratio e")
    axes[2].plot(t, (d["heat"] - d["heat"][0]) / h0, lw=0.8)
    axes[2].set_ylabel(r"(c) $h/h_0$")
    axes[3].semilogy(t, np.maximum(d["acoustic_emission"] / a0, 1e-30), lw=0.4)
    axes[3].set_ylabel(r"(d) AE $/a_0$")
    axes[3].set_xlabel(r"$t/t_c$")
    fig.suptitle(r"rotating disks, $\mu$ = 0.5: quakes are abrupt drops of $\mu^*$ with compaction", fontsize=9)
    fig.tight_layout()
    fig.savefig(os.path.join(out, "test.png"), dpi=130)
    plt.close(fig)


def snapshot_pair(run, strain, span):
    """The shear-stage snapshot nearest `strain` and the one `span` of strain before it."""
    f = read_run(run)
    # Chosen by their attributes, read with the file: only the two snapshots drawn are read.
    attrs = f.snapshot_attrs()
    shear = [i for i, a in enumerate(attrs) if a["stage"] == int(gouge.Stage.SHEAR)]
    strains = np.array([attrs[i]["shear_strain"] for i in shear])
    if len(shear) < 2:
        sys.exit(f"{run}: fewer than two shear-stage snapshots")
    k = int(np.argmin(np.abs(strains - strain)))
    j = int(np.argmin(np.abs(strains - (strains[k] - span))))
    j = min(j, k - 1) if k > 0 else 0
    k = max(k, j + 1)
    snaps = []
    for i in (shear[j], shear[k]):
        g = f.snapshot(i)
        s = {"name": f.snapshot_names()[i], **g.attrs, "L": f["timeseries"].attrs["cell_length"]}
        s.update(g["particles"].datasets)
        s.update({"contact_" + k_: v for k_, v in g["contacts"].datasets.items()})
        snaps.append(s)
    return snaps


def draw_disks(ax, s):
    coll = plot_snapshot.disks(ax, s)
    ax.set_xticks([])
    ax.set_yticks([])
    return coll


def displacement_fluctuation(a, b, bin_width=2.0):
    """Displacement of the free disks from snapshot a to b minus the layer's mean
    displacement profile <u>(y) (bins of one mean diameter, interpolated): what is left
    are the blocks and vortices, whatever the shape of the mean flow (often a band)."""
    free = b["kind"] == 0
    u = (b["displacement"] - a["displacement"])[free]
    y = b["position"][free, 1]
    edges = np.arange(y.min(), y.max() + bin_width, bin_width)
    which = np.clip(np.digitize(y, edges) - 1, 0, len(edges) - 2)
    centres, means = [], []
    for k in range(len(edges) - 1):
        m = which == k
        if m.any():
            centres.append(y[m].mean())
            means.append(u[m].mean(axis=0))
    means = np.array(means)
    mean_u = np.stack([np.interp(y, centres, means[:, c]) for c in (0, 1)], axis=1)
    return free, u - mean_u


def fig_dfield(runs, out, strain, span):
    """Fig. dfield: displacement fields over a short window, (a) non-rotating, (b) rotating."""
    fig, axes = plt.subplots(2, 1, figsize=(8, 9.5))
    for ax, (rotation, run), panel in zip(axes, sorted(runs.items()), ("(a) non-rotating", "(b) rotating")):
        a, b = snapshot_pair(run, strain, span)
        free, u = displacement_fluctuation(a, b)
        draw_disks(ax, b)
        p = b["position"][free]
        m = np.hypot(u[:, 0], u[:, 1])
        q = ax.quiver(p[:, 0], p[:, 1], u[:, 0], u[:, 1], m, cmap="viridis", angles="xy", scale_units="xy",
                      scale=max(np.percentile(m, 98), 1e-30) / 3.0, width=0.003)
        fig.colorbar(q, ax=ax, shrink=0.8, label=r"$|u - \langle u \rangle(y)|$")
        ax.set_title(f"{panel}, μ = 0.5: displacement from strain {a['shear_strain']:.3f} to "
                     f"{b['shear_strain']:.3f}, the mean profile ⟨u⟩(y) subtracted", fontsize=8)
    fig.tight_layout()
    fig.savefig(os.path.join(out, "dfield.png"), dpi=130)
    plt.close(fig)


def fig_slid_roll(run, cg, out, strain):
    """Fig. slid_roll: (a) vorticity, (b) objective velocities, (c) dislocation, (d) rolling,
    rotating disks at mu = 0.5, each panel on its own colour scale."""
    _, s = snapshot_pair(run, strain, 0.0)
    fig, axes = plt.subplots(4, 1, figsize=(8, 15))
    try:
        f = gouge.read_fields(cg)
    except gouge.FormatError as e:
        sys.exit(f"paper_figures.py: {e}")
    x, y = f["grid/x"], f["grid/y"]
    vort = 2 * f["mean/continuum_rotation"]
    window = f.attrs.get("strain_window", None)
    finite = vort[np.isfinite(vort)]  # NaN where no material (outside the plates)
    vmax = symmetric_limit(finite)
    im = axes[0].pcolormesh(x, y, vort, cmap="RdBu_r", vmin=-vmax, vmax=vmax, shading="auto")
    draw_disks(axes[0], s).set_alpha(0.15)
    fig.colorbar(im, ax=axes[0], shrink=0.8, label=r"vorticity $\partial_x u_y - \partial_y u_x$")
    axes[0].set_title("(a) vorticity of the coarse-grained velocity (gouge cg, snapshots around strain "
                      f"{strain:g})" + (f", window {window}" if window is not None else ""), fontsize=8)
    segs = contact_segments(s)
    # (b) Each contact's two objective velocities, s^ij on the half of the branch on disk
    # i's side and s^ji on j's (their difference is the dislocation of (c)).
    mid = segs.mean(axis=1)
    halves = np.concatenate([np.stack([segs[:, 0], mid], axis=1), np.stack([mid, segs[:, 1]], axis=1)])
    obj = s["contact_objective_velocity"]
    panels = ((axes[1], halves, np.concatenate([obj[:, 0], obj[:, 1]]),
               "(b) objective velocities $s^{ij}$, $s^{ji}$, each on its disk's half of the branch"),
              (axes[2], segs, s["contact_dislocation"], r"(c) dislocation $V_{dis} = s^{ij} - s^{ji}$"),
              (axes[3], segs, s["contact_rolling"], r"(d) rolling $V_{roll}$"))
    for ax, segs, v, title in panels:
        draw_disks(ax, s)
        vm = symmetric_limit(v)
        lc = LineCollection(segs, cmap="coolwarm", linewidths=0.6 + 2.5 * np.minimum(np.abs(v) / vm, 1))
        lc.set_array(v)
        lc.set_clim(-vm, vm)
        ax.add_collection(lc)
        fig.colorbar(lc, ax=ax, shrink=0.8)
        ax.set_title(f"{title} (own scale: ±{vm:.2g})", fontsize=8)
    fig.suptitle(f"rotating disks, mu = 0.5, snapshot at shear strain {s['shear_strain']:.3f}", fontsize=9)
    fig.tight_layout()
    fig.savefig(os.path.join(out, "slid_roll.png"), dpi=130)
    plt.close(fig)


def quake_table(rows):
    """Every quake of the study's mu = 0.5 runs (both rotations, all packings)."""
    table = []
    for r in rows:
        if not (r["ok"] and r["main"] and r["mu"] == 0.5):
            continue
        for q in quake_catalogue.from_run(read_run(os.path.join(r["dir"], "run.h5")))[0]:
            table.append({"run": r["run"], "rotation": r["rotation"], "mu": r["mu"], "seed": r["seed"],
                          **{k: q[k] for k in quake_catalogue.FIELDS if k not in ("start", "end")}})
    return table


def fig_quakes(table, out):
    fig, axes = plt.subplots(1, 2, figsize=(11, 4.5))
    for rotation, color in ((True, "C0"), (False, "C3")):
        sizes = np.sort([q["relative_size"] for q in table if q["rotation"] == rotation])
        if len(sizes) == 0:
            continue
        ccdf = 1.0 - np.arange(len(sizes)) / len(sizes)
        axes[0].loglog(sizes, ccdf, color=color, drawstyle="steps-post", label=f"{label(rotation)} ({len(sizes)})")
        q = [x for x in table if x["rotation"] == rotation]
        size = np.array([x["relative_size"] for x in q])
        compacts = np.array([x["compaction"] > 0 for x in q])
        edges = np.geomspace(size.min(), size.max() * 1.0001, 9)
        which = np.digitize(size, edges) - 1
        centre, fraction, err = [], [], []
        for k in range(len(edges) - 1):
            m = which == k
            if m.sum() >= 5:
                f_ = compacts[m].mean()
                centre.append(math.sqrt(edges[k] * edges[k + 1]))
                fraction.append(f_)
                err.append(math.sqrt(f_ * (1 - f_) / m.sum()))
        axes[1].errorbar(centre, fraction, yerr=err, color=color, marker="o", ms=3, capsize=2, label=label(rotation))
    axes[0].set_xlabel(r"stress drop $\Delta\mu^*/\mu_s$")
    axes[0].set_ylabel("fraction of quakes at least this large")
    axes[0].legend(fontsize=8)
    axes[0].set_title(r"(a) size distribution, $\mu$ = 0.5, all packings", fontsize=9)
    axes[1].set_xscale("log")
    axes[1].set_xlabel(r"stress drop $\Delta\mu^*/\mu_s$")
    axes[1].set_ylabel("fraction of quakes that compact the layer")
    axes[1].axhline(0.5, color="k", lw=0.5, ls=":")
    axes[1].set_ylim(0, 1)
    axes[1].legend(fontsize=8)
    axes[1].set_title("(b) compaction with the stress drop (bins of size, ≥ 5 quakes)", fontsize=9)
    fig.tight_layout()
    fig.savefig(os.path.join(out, "quakes.png"), dpi=130)
    plt.close(fig)


QUAKE_COLUMNS = ("sample", "time", "t_over_t_c", "shear_strain", "mu_eff", "void_ratio", "power_over_p0_L_v0",
                 "heat_over_h0", "in_quake") + tuple(m[0] + "_over_v0" for m in MODES)


def quake_window(start, end, n):
    """The samples drawn around a quake of samples start..end (of n): three durations (at
    least 20 samples) before it, for the stick before the shock, and six (at least 40)
    after it, for the aftershock."""
    length = max(end - start, 1)
    return max(start - max(3 * length, 20), 0), min(end + max(6 * length, 40), n - 1)


def fig_quake(run, out, mu=None):
    """Fig. quake: the largest quake of a run's critical state (scripts/quakes.py's
    catalogue) at every time-series sample, against (t - t_start)/t_c: (a) mu*, (b) void
    ratio e, (c) the friction heat rate P/(L p0 v0) = d(h/h0)/d(t/t_c), (d) the four modes'
    mean |V| over v0 (log axis; a mode that is zero throughout, rolling without rotation, is
    left out of it). Writes quake_event.png and quake_event.csv (QUAKE_COLUMNS) into `out`;
    returns the quake (its dict, with `time`, the model time of its start) or None when
    the run has no quake."""
    f = read_run(run)
    quakes, series = quake_catalogue.from_run(f)
    if not quakes:
        print(f"paper_figures.py: {run}: no quake in the critical state, no quake_event.png")
        return None
    q = max(quakes, key=lambda x: x["size"])
    attrs = f["timeseries"].attrs
    t_c, h0, v0 = attrs["t_c"], attrs["h0"], attrs["shear_velocity"]
    d = {k: f.series(k) for k in ("time", "shear_strain", "mu_eff", "void_ratio", "power", "heat")
         + tuple(m[0] for m in MODES)}
    # The catalogue's indices are of its critical-state series: the same samples, found
    # in the shear stage's rows by their time.
    start, end = (int(np.searchsorted(d["time"], series["time"][q[k]])) for k in ("start", "end"))
    lo, hi = quake_window(start, end, len(d["time"]))
    w = slice(lo, hi + 1)
    t0 = d["time"][start]
    t = (d["time"][w] - t0) / t_c
    t_end = (d["time"][end] - t0) / t_c
    rate = d["power"][w] / (h0 / t_c)  # h0 / t_c = L p0 v0
    rotating = bool(attrs.get("rotation", 1))
    fig, axes = plt.subplots(4, 1, figsize=(7, 9.5), sharex=True)
    axes[0].plot(t, d["mu_eff"][w], ".-", ms=2.5, lw=0.8)
    axes[0].set_ylabel(r"(a) $\mu^* = F_t/F_n$")
    axes[1].plot(t, d["void_ratio"][w], ".-", ms=2.5, lw=0.8)
    axes[1].set_ylabel("(b) void ratio e")
    axes[2].plot(t, rate, ".-", ms=2.5, lw=0.8)
    axes[2].set_ylabel("(c) heat rate\n" + r"$P/(L p_0 v_0)$")
    table = {"sample": np.arange(lo, hi + 1), "time": d["time"][w], "t_over_t_c": t,
             "shear_strain": d["shear_strain"][w], "mu_eff": d["mu_eff"][w], "void_ratio": d["void_ratio"][w],
             "power_over_p0_L_v0": rate, "heat_over_h0": (d["heat"][w] - d["heat"][start]) / h0,
             "in_quake": ((np.arange(lo, hi + 1) >= start) & (np.arange(lo, hi + 1) <= end)).astype(int)}
    for k, (key, name, marker) in enumerate(MODES):
        v = d[key][w] / v0
        table[key + "_over_v0"] = v
        if np.any(v > 0):
            axes[3].semilogy(t, np.where(v > 0, v, np.nan), marker=marker, ms=3, lw=0.7, color=f"C{k}",
                             label=name, markevery=max(len(t) // 60, 1))
        else:
            axes[3].plot([], [], " ", label=f"{name}: 0 throughout" + ("" if rotating else " (no rotation)"))
    axes[3].legend(fontsize=7, ncol=2)
    axes[3].set_ylabel(r"(d) $\langle |V| \rangle / v_0$")
    axes[3].set_xlabel(r"$(t - t_{start})/t_c$, $t_c = L/v_0$ (every sample)")
    axes[3].ticklabel_format(axis="x", style="sci", scilimits=(-2, 3))
    for ax in axes:
        ax.axvspan(0, t_end, color="C3", alpha=0.12, lw=0)
        ax.axvline(0, color="C3", lw=0.8, ls="--")
        ax.axvline(t_end, color="C3", lw=0.8, ls=":")
    axes[0].plot([], [], color="C3", ls="--", lw=0.8, label="start")
    axes[0].plot([], [], color="C3", ls=":", lw=0.8, label="end")
    axes[0].legend(fontsize=7, loc="upper right")
    fig.suptitle(f"{label(rotating)} disks" + (f", μ = {mu:g}" if mu is not None else "")
                 + f": the largest of {len(quakes)} quakes, at strain {q['start_strain']:.3f}: "
                 rf"$\Delta\mu^*$ = {q['size']:.3g} ({100 * q['relative_size']:.0f} % of $\mu_s$), "
                 f"Δe = {q['compaction']:.2g}, {end - start} samples", fontsize=8)
    fig.tight_layout()
    fig.savefig(os.path.join(out, "quake_event.png"), dpi=130)
    plt.close(fig)
    rows = [dict(zip(QUAKE_COLUMNS, vals)) for vals in zip(*(table[c] for c in QUAKE_COLUMNS))]
    write_csv(os.path.join(out, "quake_event.csv"), rows)
    return dict(q, time=float(t0), samples=end - start)


# ----------------------------------------------------------------------- comparison

def fmt(mean, err, digits=3):
    if math.isnan(mean):
        return "—"
    if math.isnan(err):
        return f"{mean:.{digits}g}"
    return f"{mean:.{digits}g} ± {err:.1g}" if err < 10 else f"{mean:.{digits}g} ± {err:.0f}"


Row = collections.namedtuple("Row", "claim paper gouge ok tolerance")
Cell = collections.namedtuple("Cell", "name rows quakes")
RULE = "|Δ| ≤ 2σ or 10 % of the paper's value"
NOT_JUDGED = "not judged: the paper gives no number"


def agrees(value, error, paper, paper_error=0.0):
    """The table's one rule for a number the paper states: `value` agrees when it lies
    within 2σ of `paper`, σ being Gouge's standard error `error` in quadrature with the
    paper's `paper_error` (0 where the paper gives none), or within 10 % of `paper`.
    Returns (agrees, the tolerance applied, in words). Without an error (nan: fewer than
    two packings, or a grid point) only the 10 % is left."""
    sigma = math.hypot(error, paper_error) if not math.isnan(error) else (paper_error or math.nan)
    two_sigma = 0.0 if math.isnan(sigma) else 2 * sigma
    band = 0.1 * abs(paper)
    ok = bool(abs(value - paper) <= max(two_sigma, band))  # False for a nan value
    if math.isnan(sigma):
        return ok, f"|Δ| ≤ 10 % = {short(band)} (no σ)"
    how = f" (σ with the paper's ±{short(paper_error)} in quadrature)" if paper_error else ""
    return ok, f"|Δ| ≤ 2σ = {short(two_sigma)}{how} or 10 % = {short(band)}"


def short(x):
    """Two digits, without an exponent where the number is large."""
    return f"{x:.2g}" if abs(x) < 100 else f"{x:.0f}"


def at_least(value, error, bound):
    """A lower bound the paper states ("at least three orders of magnitude"): met at or
    above it; below it, the one rule against the bound decides."""
    ok, tol = agrees(value, error, bound)
    return ok or value >= bound, f"≥ {bound:.0f}; below it, {tol}"


def claim_of(claim, cell):
    return f"{claim}; {cell.name}"


def not_run(claim, cell, paper, tolerance=RULE):
    """The row of a claim this cell has no runs for: shown, so no claim goes missing."""
    return Row(claim_of(claim, cell), paper, "not run", None, tolerance)


def value_row(claim, cell, paper, value, paper_text=None, digits=3):
    """A number the paper states against Gouge's (mean, error, packings), by the one rule."""
    m, e, n = value
    text = paper_text or f"{paper:g}"
    if n == 0:
        return not_run(claim, cell, text)
    ok, tol = agrees(m, e, paper)
    return Row(claim_of(claim, cell), text, fmt(m, e, digits), ok, tol)


def cells(rows, quakes, size_rows=(), size_quakes=()):
    """The study's cell and the paper's: every claim is shown for both."""
    return (Cell(f"{disks(rows, 400)} disks", list(rows), list(quakes)),
            Cell(f"{disks(size_rows, 1600)} disks (the paper's cell)", list(size_rows), list(size_quakes)))


def main_runs(rows, rotation, mu):
    return [r for r in rows if r["ok"] and r["main"] and r["rotation"] == rotation and r["mu"] == mu]


def nearest_mu(values, target):
    """The mu of `values` nearest `target` on the figures' log axis."""
    return min(values, key=lambda mu: abs(math.log(mu / target)))


def crossings_with_error(rows, rotation):
    """(mu, error) where the mean mu_s - mu changes sign, interpolated linearly in log mu;
    the error propagates the two neighbouring means' standard errors (nan without them)."""
    pts = [(mu, *mean_over_seeds(rows, "mu_s", rotation, mu)) for mu in mus(rows)]
    pts = [p for p in pts if p[3] > 0]
    out = []
    for (m0, s0, e0, _), (m1, s1, e1, _) in zip(pts, pts[1:]):
        d0, d1 = s0 - m0, s1 - m1
        if d0 * d1 < 0:
            span = math.log(m1 / m0)
            c = math.exp(math.log(m0) + span * d0 / (d0 - d1))
            out.append((c, c * span * math.hypot(d1 * e0, d0 * e1) / (d0 - d1) ** 2))
    return out


def crossings(rows, rotation):
    """Where the mean mu_s - mu changes sign, interpolated linearly in log mu."""
    return [c for c, _ in crossings_with_error(rows, rotation)]


def limit_rows(cs, lo, hi):
    res = []
    for mu, limit, paper in ((lo, "0", {True: 0.1, False: 0.1}), (hi, "∞", {True: 0.34, False: 1.43})):
        for rot in (True, False):
            for cell in cs:
                res.append(value_row(f"μ_s as μ → {limit}, {label(rot)} (μ = {mu:g})", cell, paper[rot],
                                     mean_over_seeds(cell.rows, "mu_s", rot, mu)))
    return res


def cell_size_rows(cs):
    """The two cells side by side at each mu of the paper's cell (non-rotating): the
    evidence of the cell size, no claim of the paper's."""
    small, big = cs
    res = []
    for mu in mus(big.rows):
        a, b = (mean_over_seeds(c.rows, "mu_s", False, mu) for c in (big, small))
        if a[2] and b[2]:
            res.append(Row(f"μ_s, non-rotating, μ = {mu:g}: {big.name} against {small.name}", "—",
                           f"{fmt(a[0], a[1])} against {fmt(b[0], b[1])}", None,
                           NOT_JUDGED + " (the two cells compared)"))
    return res


def crossing_row(cell, rot, paper):
    """One end of the paper's window: where this rotation's mu_s crosses mu."""
    end = "lower" if rot else "upper"
    claim = f"{end} end of the window ({label(rot)} μ_s = μ)"
    if not seed_means(cell.rows, "mu_s", rot):
        return not_run(claim, cell, f"{paper:g}")
    c = crossings_with_error(cell.rows, rot)
    if len(c) != 1:
        return Row(claim_of(claim, cell), f"{paper:g}", f"{len(c)} crossings: {[round(x, 3) for x, _ in c]}",
                   False, RULE + ", of the one crossing there should be")
    ok, tol = agrees(c[0][0], c[0][1], paper)
    return Row(claim_of(claim, cell), f"{paper:g}", fmt(c[0][0], c[0][1], 2), ok, tol)


def window_rows(cs):
    """The paper's window 0.28 < mu < 1.42 is where rotating mu_s < mu < non-rotating
    mu_s: its ends are the two crossings of mu_s = mu, one per rotation."""
    res = []
    for cell in cs:
        lower, upper = crossing_row(cell, True, 0.28), crossing_row(cell, False, 1.42)
        res += [lower, upper]
        claim = "window where rotating μ_s < μ < non-rotating μ_s"
        if "not run" in (lower.gouge, upper.gouge):
            res.append(not_run(claim, cell, "0.28 < μ < 1.42", "both ends by the rule: " + RULE))
            continue
        c_rot, c_non = crossings(cell.rows, True), crossings(cell.rows, False)
        both = len(c_rot) == 1 and len(c_non) == 1
        res.append(Row(claim_of(claim, cell), "0.28 < μ < 1.42",
                       f"{c_rot[0]:.2g} < μ < {c_non[0]:.2g}" if both else
                       f"crossings of μ_s = μ: rotating {[round(x, 3) for x in c_rot]}, non-rotating "
                       f"{[round(x, 3) for x in c_non]}",
                       bool(lower.ok and upper.ok), f"both ends by the rule: lower {lower.tolerance}; "
                                                     f"upper {upper.tolerance}"))
    return res


def throughout_rows(cs):
    """Inside the paper's window, non-rotating mu_s above mu and rotating mu_s below it."""
    res = []
    for rot, side in ((False, ">"), (True, "<")):
        claim = f"{label(rot)} μ_s {side} μ throughout 0.28 < μ < 1.42"
        crit = f"mean μ_s {side} μ at every μ of the cell in [0.28, 1.42]"
        for cell in cs:
            inside = [(mu, m) for mu, m, _, _ in seed_means(cell.rows, "mu_s", rot) if 0.28 <= mu <= 1.42]
            if not inside:
                res.append(not_run(claim, cell, "yes", crit))
                continue
            wrong = [mu for mu, m in inside if not (m > mu if side == ">" else m < mu)]
            res.append(Row(claim_of(claim, cell), "yes",
                           "yes" if not wrong else f"no at μ = {', '.join(f'{x:g}' for x in wrong)}",
                           not wrong, crit))
    return res


def rock_friction_rows(cs, study_mus):
    """The concluding remarks, rotating disks at mu = 0.6-0.9: mu_s rises 0.30 -> 0.35
    while mu_h falls 0.28 -> 0.22; and mu_h about 0.25 at mu = 0.5 (the quake section)."""
    res = []
    for key, name, papers in (("mu_s", "μ_s", ((0.6, "0.30"), (0.9, "0.35"))),
                              ("mu_h", "μ_h", ((0.6, "0.28"), (0.9, "0.22")))):
        for target, paper in papers:
            mu = nearest_mu(study_mus, target)
            for cell in cs:
                res.append(value_row(f"{name} at μ = {target:g} (the study's nearest μ = {mu:g}), rotating",
                                     cell, float(paper), mean_over_seeds(cell.rows, key, True, mu), paper))
    if 0.5 in study_mus:
        for cell in cs:
            res.append(value_row("μ_h at μ = 0.5, rotating", cell, 0.25, mean_over_seeds(cell.rows, "mu_h", True, 0.5),
                                 "≈ 0.25"))
    return res


def peak_rows(cs):
    res = []
    for rot, paper in ((True, 0.5), (False, 1.0)):
        claim = f"μ_h peaks at, {label(rot)}"
        for cell in cs:
            pts = [(mu, m) for mu, m, _, _ in seed_means(cell.rows, "mu_h", rot)]
            if not pts or not pts[0][0] <= paper <= pts[-1][0]:
                res.append(not_run(claim, cell, f"μ ≈ {paper}", RULE + ", on the μ of the largest mean μ_h"))
                continue
            peak = max(pts, key=lambda p: p[1])
            ok, tol = agrees(peak[0], math.nan, paper)
            res.append(Row(claim_of(claim, cell), f"μ ≈ {paper}", f"μ = {peak[0]:g} (μ_h = {peak[1]:.3g})", ok,
                           "the μ of the largest mean μ_h: " + tol))
    return res


def percent(change, err):
    return f"{100 * change:+.1f} %" if math.isnan(err) else f"{100 * change:+.1f} ± {100 * err:.1f} %"


def ratio_of_means(a, b):
    """a/b and its error from the two means' relative errors (nan without them)."""
    r = a[0] / b[0]
    return r, (abs(r) * math.hypot(a[1] / a[0], b[1] / b[0]) if not (math.isnan(a[1]) or math.isnan(b[1]))
               else math.nan)


def rotation_ratio_rows(cs, hi):
    """"For larger values [of mu] it is affected by almost one order of magnitude"."""
    res = []
    claim = f"μ_h non-rotating / rotating at μ = {hi:g}"
    for cell in cs:
        a, b = (mean_over_seeds(cell.rows, "mu_h", rot, hi) for rot in (False, True))
        if not (a[2] and b[2]):
            res.append(not_run(claim, cell, "almost 10"))
            continue
        r, e = ratio_of_means(a, b)
        ok, tol = agrees(r, e, 10.0)
        res.append(Row(claim_of(claim, cell), "almost 10", fmt(r, e, 2), ok, tol))
    return res


def share_means(rows, rotation, mu):
    """Friction heat and viscous dissipation per unit of plate work, mean over the packings
    (nan without the runs' files)."""
    shares = [energy_shares(r["dir"]) for r in main_runs(rows, rotation, mu)]
    return tuple(float(np.nanmean([x[k] for x in shares])) if any(not math.isnan(x[k]) for x in shares)
                 else math.nan for k in (0, 1))


def heat_share_rows(cs, hi):
    """"Well below 1" is no number: the criterion below is stated in the table."""
    res = []
    crit = "μ_h / μ_s < 0.7 (taken as well below 1)"
    paper = "well below 1 (μ_h falls at large μ, μ_s does not)"
    for rot in (True, False):
        claim = f"μ_h / μ_s at μ = {hi:g}, {label(rot)}"
        for cell in cs:
            h, s = (mean_over_seeds(cell.rows, key, rot, hi) for key in ("mu_h", "mu_s"))
            if not (h[2] and s[2]):
                res.append(not_run(claim, cell, paper, crit))
                continue
            heat, viscous = share_means(cell.rows, rot, hi)
            text = f"{h[0] / s[0]:.3f}" + (f"; of the plate work, friction heat {heat:.3f}, viscous {viscous:.4f}"
                                           if not math.isnan(heat) else "")
            res.append(Row(claim_of(claim, cell), paper, text, h[0] / s[0] < 0.7, crit))
    return res


def heat_over_viscous(rows, rotation):
    """(mu, mean, error, packings) of friction heat / viscous dissipation over the critical
    state at each mu whose runs have their files."""
    out = []
    for mu in mus(rows):
        shares = [energy_shares(r["dir"]) for r in main_runs(rows, rotation, mu)]
        v = [h / w if w > 0 else math.inf for h, w in shares if not math.isnan(h)]
        if v:
            err = float(np.std(v, ddof=1) / math.sqrt(len(v))) if len(v) > 1 and math.inf not in v else math.nan
            out.append((mu, float(np.mean(v)), err, len(v)))
    return out


def viscous_rows(cs):
    """"The frictional dissipation is at least three orders of magnitude larger than the
    viscous dissipation", in the critical state of every run: judged on the smallest
    ratio over the cell's mu."""
    res = []
    paper = "≥ 1e3 (at least three orders of magnitude)"
    for rot in (True, False):
        claim = f"friction heat / viscous dissipation in the critical state, {label(rot)}, the smallest over μ"
        for cell in cs:
            if not seed_means(cell.rows, "mu_s", rot):
                res.append(not_run(claim, cell, paper, "≥ 1000; below it, " + RULE))
                continue
            per_mu = heat_over_viscous(cell.rows, rot)
            if not per_mu:
                res.append(Row(claim_of(claim, cell), paper, "no run.h5 files", None, "≥ 1000; below it, " + RULE))
                continue
            mu, m, e, _ = min(per_mu, key=lambda x: x[1])
            ok, tol = at_least(m, e, 1e3)
            above = [f"{x[0]:g}" for x in per_mu if x[1] >= 1e3]
            res.append(Row(claim_of(claim, cell), paper, f"{fmt(m, e)} at μ = {mu:g}; "
                           + (f"≥ 1e3 at μ = {', '.join(above)}" if above else "below 1e3 at every μ"), ok, tol))
    return res


def side_rows(cs, lo, hi):
    """Small mu dissipates more than simple shear (mu_h > mu), large mu less (mu_h < mu)."""
    res = []
    for mu, side, size in ((lo, ">", "small"), (hi, "<", "large")):
        for rot in (True, False):
            claim = f"μ_h {side} μ at {size} μ, {label(rot)} (μ = {mu:g})"
            crit = f"mean μ_h {side} μ"
            for cell in cs:
                m, e, n = mean_over_seeds(cell.rows, "mu_h", rot, mu)
                if n == 0:
                    res.append(not_run(claim, cell, "yes", crit))
                    continue
                res.append(Row(claim_of(claim, cell), "yes", f"μ_h = {fmt(m, e)}", m > mu if side == ">" else m < mu,
                               crit))
    return res


def quarter_rows(cs, hi):
    res = []
    claim = f"critical state, non-rotating μ = {hi:g}: mean μ* over each quarter of the strain"
    for cell in cs:
        if not main_runs(cell.rows, False, hi):
            res.append(not_run(claim, cell, "—", NOT_JUDGED))
            continue
        quarters = quarter_means(cell.rows, False, hi)
        res.append(Row(claim_of(claim, cell), "—", ", ".join(fmt(m, e) for m, e in quarters) if quarters
                       else "fewer than two run.h5 files", None, NOT_JUDGED + " (a check of the critical state)"))
    return res


def rotation_effect_rows(cs, lo):
    """"For small values of mu the strength [and the heat] is not affected by grain
    rotation": the rotating mean judged against the non-rotating one, both with errors."""
    res = []
    for key in ("mu_s", "mu_h"):
        claim = f"rotation changes {key.replace('mu_', 'μ_')} at μ = {lo:g} by"
        for cell in cs:
            a, b = (mean_over_seeds(cell.rows, key, rot, lo) for rot in (True, False))
            if not (a[2] and b[2]):
                res.append(not_run(claim, cell, "nothing", "the non-rotating value as the paper's: " + RULE))
                continue
            d, e = ratio_of_means(a, b)
            ok, tol = agrees(a[0], a[1], b[0], 0.0 if math.isnan(b[1]) else b[1])
            res.append(Row(claim_of(claim, cell), "nothing", percent(d - 1, e), ok,
                           "the non-rotating value as the paper's: " + tol))
    return res


def mode_claim(rot, small):
    """The paper's statement on the modes at small or large mu, and the criterion that
    judges it (the modes' order: the paper gives no numbers)."""
    if small:
        paper = "sliding and rigid body dominant; rolling " + ("much lower" if rot else "absent")
        # Dislocation equals sliding when almost every contact slides, so the two
        # dominant modes share the top three with it.
        crit = "sliding and rigid body among the three largest; " + (
            "rolling the smallest" if rot else "rolling absent by construction")
        return paper, crit
    top = ["rigid body", "rolling", "dislocation"] if rot else ["rigid body", "dislocation"]
    return (f"sliding negligible; {', '.join(top)} dominant",
            f"|V_slid| < 0.1 × the largest mode; {', '.join(top)} the {len(top)} largest")


def modes_ok(modes, rot, small):
    names = [n for _, n in modes]
    if small:
        return {"sliding", "rigid body"} <= set(names[:3]) and (not rot or names[-1] == "rolling")
    top = {"rigid body", "rolling", "dislocation"} if rot else {"rigid body", "dislocation"}
    return dict((n, v) for v, n in modes)["sliding"] < 0.1 * modes[0][0] and set(names[:len(top)]) == top


def mode_rows(cs, lo, hi):
    res = []
    for mu in (lo, hi):
        for rot in (True, False):
            paper, crit = mode_claim(rot, mu == lo)
            claim = f"modes at μ = {mu:g}, {label(rot)}"
            for cell in cs:
                if not main_runs(cell.rows, rot, mu):
                    res.append(not_run(claim, cell, paper, crit))
                    continue
                v0 = main_v0(cell.rows, mu)
                modes = sorted(((mean_over_seeds(cell.rows, k, rot, mu)[0] / v0, n) for k, n, _ in MODES
                                if rot or k != "mean_abs_rolling"), reverse=True)
                res.append(Row(claim_of(claim, cell), paper, " > ".join(n for _, n in modes) + " (|V|/v0: "
                               + ", ".join(f"{v:.2g}" for v, _ in modes) + ")", modes_ok(modes, rot, mu == lo), crit))
    return res


def halving_rows(cs, lo, hi):
    """The paper's quasi-static criterion: halving v0 changes mu_s by less than 5 %."""
    res = []
    crit = "|Δμ_s| < 5 % (the paper's criterion)"
    for mu in (lo, hi):
        for rot in (True, False):
            for cell in cs:
                v0s = sorted({r["v0"] for r in cell.rows if r["mu"] == mu and r["rotation"] == rot})
                if len(v0s) < 2:
                    res.append(not_run(f"halving v0 at μ = {mu:g}, {label(rot)}", cell, "< 5 %", crit))
                    continue
                fast, slow = (mean_over_seeds(cell.rows, "mu_s", rot, mu, v0=v) for v in (v0s[-1], v0s[0]))
                d, e = ratio_of_means(slow, fast)
                res.append(Row(claim_of(f"halving v0 ({v0s[-1]:g} → {v0s[0]:g}) at μ = {mu:g}, {label(rot)}", cell),
                               "< 5 %", percent(d - 1, e), abs(d - 1) < 0.05, crit))
    return res


def quake_rows(cs):
    res = []
    paper = "abrupt drop with sudden compaction"
    crit = "more than 75 % of the drops ≥ 0.5 μ_s compact the layer"
    for rot in (True, False):
        claim = f"quakes at μ = 0.5, {label(rot)}: drops of μ* with compaction"
        for cell in cs:
            q = [x for x in cell.quakes if x["rotation"] == rot]
            if not q:
                res.append(not_run(claim, cell, paper, crit))
                continue
            large = [x for x in q if x["relative_size"] >= 0.5]
            if not large:
                res.append(Row(claim_of(claim, cell), paper, f"{len(q)} drops ≥ 0.05 μ_s, none ≥ 0.5 μ_s", False, crit))
                continue
            compacting = sum(1 for x in large if x["compaction"] > 0) / len(large)
            res.append(Row(claim_of(claim, cell), paper,
                           f"{len(q)} drops ≥ 0.05 μ_s; of the {len(large)} ≥ 0.5 μ_s, {100 * compacting:.0f} % "
                           "compact the layer", compacting > 0.75, crit))
    return res


def comparison(rows, quakes, size_rows=(), size_quakes=()):
    """Row(claim, paper, gouge, ok, tolerance) for every number and statement of the
    paper's, each for the study's 400 disks and for `size_rows`, runs on the paper's
    1600-disk cell ("not run" where a cell has no runs for it). `ok` is None where
    nothing is judged; `tolerance` says what decided."""
    lo, hi = min(mus(rows)), max(mus(rows))
    cs = cells(rows, quakes, size_rows, size_quakes)
    return (limit_rows(cs, lo, hi) + cell_size_rows(cs) + quarter_rows(cs, hi) + window_rows(cs)
            + throughout_rows(cs) + rock_friction_rows(cs, mus(rows)) + peak_rows(cs) + side_rows(cs, lo, hi)
            + rotation_ratio_rows(cs, hi) + heat_share_rows(cs, hi) + viscous_rows(cs)
            + rotation_effect_rows(cs, lo) + mode_rows(cs, lo, hi) + halving_rows(cs, lo, hi) + quake_rows(cs))


def quarter_means(rows, rotation, mu):
    """Mean mu* over each quarter of the critical state's strain, averaged over the
    packings (mean, standard error per quarter): a trend would say the runs are not yet
    in their critical state. Empty without the runs' files."""
    per_run = []
    for r in main_runs(rows, rotation, mu):
        path = os.path.join(r["dir"], "run.h5")
        if not os.path.exists(path):
            continue
        _, series = quake_catalogue.from_run(read_run(path))
        edges = np.linspace(series["shear_strain"][0], series["shear_strain"][-1], 5)
        which = np.clip(np.digitize(series["shear_strain"], edges) - 1, 0, 3)
        per_run.append([series["mu_eff"][which == q].mean() for q in range(4)])
    if len(per_run) < 2:
        return []
    a = np.array(per_run)
    return list(zip(a.mean(axis=0), a.std(axis=0, ddof=1) / math.sqrt(len(a))))


@functools.lru_cache(maxsize=None)
def energy_shares(run_dir):
    """Friction heat and viscous dissipation per unit of plate work over the critical state
    (nan without the run's file). Cached: several rows read the same runs."""
    if not os.path.exists(os.path.join(run_dir, "run.h5")):
        return math.nan, math.nan
    f = read_run(os.path.join(run_dir, "run.h5"))
    keep = f.series("shear_strain", gouge.Stage.SHEAR) >= f["summary"].attrs["critical_state_start_strain"]
    d = {k: f.series(k, gouge.Stage.SHEAR)[keep] for k in ("heat", "viscous_dissipation", "drive_work", "load_work")}
    work = (d["drive_work"][-1] - d["drive_work"][0]) + (d["load_work"][-1] - d["load_work"][0])
    return ((d["heat"][-1] - d["heat"][0]) / work, (d["viscous_dissipation"][-1] - d["viscous_dissipation"][0]) / work)


def markdown(res, rows, wall):
    n_ok = sum(r["ok"] for r in rows)
    stopped = [r for r in rows if not r["ok"]]
    lines = [f"Runs: {len(rows)} ({n_ok} finished"
             + (f"; {len(stopped)} stopped: " + ", ".join(f"{r['run']} (μ = {r['mu']:g}, {label(r['rotation'])}: "
                                                           f"{r['status'].split(':')[0]})" for r in stopped)
                if stopped else "") + "). Errors: standard errors over the packings. The tolerance column gives "
             "what judged each row: the one rule's bounds for a number, the criterion for a statement.", ""]
    if wall:
        lines += [f"Wall time on this machine: the sweeps of the study {wall[0]} s, the field runs {wall[1]} s.", ""]
    lines += ["| what the paper states | paper | Gouge | agrees | tolerance |", "|---|---|---|---|---|"]
    lines += ["| " + " | ".join(cell_text(x) for x in (r.claim, r.paper, r.gouge, agreement(r.ok), r.tolerance)) + " |"
              for r in res]
    return "\n".join(lines) + "\n"


def cell_text(text):
    """A table cell: its own bars (|V|, |Δ|) escaped, or they would split the row."""
    return str(text).replace("|", "\\|")


def agreement(ok):
    return "—" if ok is None else "yes" if ok else "**no**"


def comparison_table(res):
    """The comparison as CSV rows, the markdown table's columns."""
    return [{"claim": r.claim, "paper": r.paper, "gouge": r.gouge, "agrees": agreement(r.ok).strip("*"),
             "tolerance": r.tolerance} for r in res]


def write_csv(path, table):
    if not table:
        return
    with open(path, "w", newline="") as f:
        w = csv.DictWriter(f, fieldnames=list(table[0].keys()))
        w.writeheader()
        w.writerows(table)


def replace_between_markers(path, text):
    with open(path) as f:
        doc = f.read()
    a, b = doc.find(BEGIN), doc.find(END)
    if a < 0 or b < a:
        sys.exit(f"{path}: no table markers '{BEGIN}' ... '{END}'")
    with open(path, "w") as f:
        f.write(doc[:a + len(BEGIN)] + "\n\n" + text + "\n" + doc[b:])


def main():
    p = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument("--study", required=True)
    p.add_argument("--fields", required=True)
    p.add_argument("--size", help="runs on the paper's 1600-disk cell (a sweep folder), optional")
    p.add_argument("--output", required=True)
    p.add_argument("--docs")
    p.add_argument("--wall-time", type=int)
    p.add_argument("--fields-wall-time", type=int)
    p.add_argument("--strain", type=float, default=1.5, help="shear strain of the field figures' snapshot")
    p.add_argument("--span", type=float, default=0.1, help="strain window of the displacement field")
    a = p.parse_args()
    os.makedirs(a.output, exist_ok=True)
    rows = read_study(a.study)
    if not any(r["ok"] for r in rows):
        sys.exit(f"{a.study}: no finished run to plot")
    size_rows = read_study(a.size) if a.size and os.path.exists(os.path.join(a.size, "summary.csv")) else []
    fig_mu_mu(rows, a.output, size_rows)
    fig_modes_mu(rows, a.output)
    fields = {r["rotation"]: os.path.join(r["dir"], "run.h5") for r in read_study(a.fields) if r["ok"]}
    if True in fields:
        fig_test(fields[True], a.output)
        cg = os.path.join(os.path.dirname(fields[True]), "cg_window", "fields.h5")
        if os.path.exists(cg):
            fig_slid_roll(fields[True], cg, a.output, a.strain)
    if len(fields) == 2:
        fig_dfield(fields, a.output, a.strain, a.span)
    quakes = quake_table(rows)
    write_csv(os.path.join(a.output, "quakes.csv"), quakes)
    if quakes:
        fig_quakes(quakes, a.output)
    # Fig. quake: the largest quake of the first non-rotating mu = 0.5 packing at its main v0.
    non_rotating = sorted((r for r in rows if r["ok"] and r["main"] and r["mu"] == 0.5 and not r["rotation"]
                           and os.path.exists(os.path.join(r["dir"], "run.h5"))), key=lambda r: r["seed"])
    if non_rotating:
        fig_quake(os.path.join(non_rotating[0]["dir"], "run.h5"), a.output, mu=0.5)
    wall = (a.wall_time, a.fields_wall_time) if a.wall_time is not None else None
    res = comparison(rows, quakes, size_rows, quake_table(size_rows))
    write_csv(os.path.join(a.output, "comparison.csv"), comparison_table(res))
    text = markdown(res, rows + size_rows, wall)
    with open(os.path.join(a.output, "reproduction.md"), "w") as f:
        f.write(text)
    if a.docs:
        replace_between_markers(a.docs, text)
    print(text)
    for name in ("test", "mu_mu", "modes_mu", "dfield", "slid_roll", "quakes", "quake_event"):
        path = os.path.join(a.output, name + ".png")
        if os.path.exists(path):
            print(path)


if __name__ == "__main__":
    main()
