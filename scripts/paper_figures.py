#!/usr/bin/python3
"""The paper's figures and its numbers beside Gouge's, from the runs of
scripts/reproduce_paper.sh (a `gouge sweep` of examples/paper_study.prm and two field
runs at mu = 0.5).

Writes into OUT: test.png, mu_mu.png, modes_mu.png, dfield.png, slid_roll.png,
quakes.png; the data behind them, mu_mu.csv, modes_mu.csv, quakes.csv; and
reproduction.md, the table of the paper's numbers against Gouge's. With --docs FILE the
table also replaces the part of FILE between its table markers.

usage: paper_figures.py --study DIR --fields DIR --output OUT [--size DIR] [--docs FILE]
                        [--wall-time S] [--fields-wall-time S]
"""
import argparse
import csv
import math
import os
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
                              "mean": mean, "error": err, "packings": n, "disks": 1600})
        for rotation, color in ((True, "C0"), (False, "C3")):
            pts = [r for r in rows if r["ok"] and r["main"] and r["rotation"] == rotation]
            ax.scatter([r["mu"] for r in pts], [r[key] for r in pts], s=12, color=color, alpha=0.45,
                       label=f"{label(rotation)}, each packing")
            m = seed_means(rows, key, rotation)
            plot_means(ax, m, color=color, lw=1.2, label=f"{label(rotation)}, mean")
            for mu, mean, err, n in m:
                table.append({"quantity": key, "rotation": rotation, "mu": mu, "v0": main_v0(rows, mu),
                              "mean": mean, "error": err, "packings": n, "disks": 400})
        lim = [min(mus(rows)), max(mus(rows))]
        ax.plot(lim, lim, "k--", lw=0.8, label=name + r" $= \mu$")
        ax.set_xscale("log")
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


def fig_modes_mu(rows, out):
    """Fig. modes_mu: mean |V| of the four contact-motion modes over v0, per packing."""
    fig, axes = plt.subplots(2, 1, figsize=(6.5, 8), sharex=True)
    table = []
    over_v0 = [dict(r, **{key: r[key] / r["v0"] for key, _, _ in MODES}) for r in rows]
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
        ax.set_ylabel(r"$\langle |V| \rangle / v_0$")
        ax.set_title(panel, fontsize=9)
        ax.legend(fontsize=7)
    axes[1].set_xlabel(r"microscopic friction $\mu$ (v0 per $\mu$: examples/paper_study.prm)")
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


# ----------------------------------------------------------------------- comparison

def fmt(mean, err, digits=3):
    if math.isnan(mean):
        return "—"
    return f"{mean:.{digits}g} ± {err:.1g}" if not math.isnan(err) else f"{mean:.{digits}g}"


def crossings(rows, rotation):
    """Where the mean mu_s - mu changes sign, interpolated linearly in log mu."""
    pts = [(mu, *mean_over_seeds(rows, "mu_s", rotation, mu)) for mu in mus(rows)]
    pts = [p for p in pts if p[3] > 0]
    out = []
    for (m0, s0, e0, _), (m1, s1, e1, _) in zip(pts, pts[1:]):
        d0, d1 = s0 - m0, s1 - m1
        if d0 * d1 < 0:
            x = math.log(m0) + (math.log(m1) - math.log(m0)) * d0 / (d0 - d1)
            out.append(math.exp(x))
    return out


def comparison(rows, quakes, size_rows=()):
    """(claim, paper, Gouge, agrees) rows for every number the paper states; `size_rows`
    are runs on the paper's 1600-disk cell, compared with the study's 400 disks."""
    lo, hi = min(mus(rows)), max(mus(rows))
    res = []

    def ms(key, rot, mu):
        return mean_over_seeds(rows, key, rot, mu)

    for rot, paper in ((True, 0.1), (False, 0.1)):
        m, e, n = ms("mu_s", rot, lo)
        res.append((f"μ_s as μ → 0, {label(rot)} (μ = {lo:g})", f"{paper}", fmt(m, e),
                    abs(m - paper) <= max(2 * (e if not math.isnan(e) else 0), 0.1 * paper)))
    for rot, paper in ((True, 0.34), (False, 1.43)):
        m, e, n = ms("mu_s", rot, hi)
        res.append((f"μ_s as μ → ∞, {label(rot)} (μ = {hi:g})", f"{paper}", fmt(m, e),
                    abs(m - paper) <= max(2 * (e if not math.isnan(e) else 0), 0.1 * paper)))
    for mu in mus(size_rows):
        big = mean_over_seeds(size_rows, "mu_s", False, mu)
        small = ms("mu_s", False, mu)
        if big[2] == 0 or small[2] == 0:
            continue
        res.append((f"μ_s, non-rotating, μ = {mu:g}: the paper's 1600-disk cell against 400 disks",
                    "1.43 as μ → ∞" if mu == max(mus(size_rows)) else "—",
                    f"{fmt(big[0], big[1])} against {fmt(small[0], small[1])}",
                    abs(big[0] - 1.43) <= max(2 * big[1], 0.143) if mu == max(mus(size_rows)) else None))
    c_big = crossings(size_rows, False)
    if len(c_big) == 1:
        res.append(("upper end of the window (non-rotating μ_s = μ) on the paper's 1600-disk cell", "1.42",
                    f"{c_big[0]:.2g}", abs(math.log(c_big[0] / 1.42)) < math.log(1.25)))
    quarters = quarter_means(rows, False, hi)
    if quarters:
        res.append((f"critical state, non-rotating μ = {hi:g}: mean μ* over each quarter of the strain", "—",
                    ", ".join(fmt(m, e) for m, e in quarters), None))
    # The paper's window 0.28 < mu < 1.42 is where rotating mu_s < mu < non-rotating
    # mu_s: its ends are the two crossings of mu_s = mu, one per rotation.
    c_rot, c_non = crossings(rows, True), crossings(rows, False)
    ends = (c_rot[0] if len(c_rot) == 1 else math.nan, c_non[0] if len(c_non) == 1 else math.nan)
    res.append(("window where rotating μ_s < μ < non-rotating μ_s", "0.28 < μ < 1.42",
                f"{ends[0]:.2g} < μ < {ends[1]:.2g}" if not any(map(math.isnan, ends)) else
                f"crossings of μ_s = μ: rotating {[round(x, 3) for x in c_rot]}, non-rotating "
                f"{[round(x, 3) for x in c_non]}",
                not any(map(math.isnan, ends)) and abs(math.log(ends[0] / 0.28)) < math.log(1.25)
                and abs(math.log(ends[1] / 1.42)) < math.log(1.25)))
    below = [mu for mu in mus(rows) if 0.28 <= mu <= 1.42 and ms("mu_s", False, mu)[0] <= mu]
    res.append(("non-rotating μ_s > μ throughout 0.28 < μ < 1.42", "yes",
                "yes" if not below else f"no at μ = {', '.join(f'{x:g}' for x in below)}", not below))
    for rot, paper in ((True, 0.5), (False, 1.0)):
        pts = [(mu, ms("mu_h", rot, mu)[0]) for mu in mus(rows)]
        pts = [p for p in pts if not math.isnan(p[1])]
        peak = max(pts, key=lambda p: p[1])
        res.append((f"μ_h peaks at, {label(rot)}", f"μ ≈ {paper}", f"μ = {peak[0]:g} (μ_h = {peak[1]:.3g})",
                    abs(math.log(peak[0] / paper)) <= math.log(2.01)))
    a, ea, _ = ms("mu_h", False, hi)
    b, eb, _ = ms("mu_h", True, hi)
    ratio = a / b
    err = ratio * math.hypot(ea / a, eb / b) if not (math.isnan(ea) or math.isnan(eb)) else math.nan
    res.append((f"μ_h non-rotating / rotating at μ = {hi:g}", "almost 10", fmt(ratio, err, 2), 5 <= ratio <= 20))
    for rot in (True, False):
        a, _, _ = ms("mu_h", rot, hi)
        b, _, _ = ms("mu_s", rot, hi)
        shares = [energy_shares(r["dir"]) for r in rows if r["ok"] and r["main"] and r["rotation"] == rot
                  and r["mu"] == hi]
        heat, viscous = (float(np.mean([x[k] for x in shares])) for k in (0, 1))
        res.append((f"μ_h / μ_s at μ = {hi:g}, {label(rot)}", "well below 1 (μ_h falls at large μ, μ_s does not)",
                    f"{a / b:.3f}; of the plate work, friction heat {heat:.3f}, viscous {viscous:.4f}",
                    a / b < 0.7))
    for key in ("mu_s", "mu_h"):
        a, ea, _ = ms(key, True, lo)
        b, eb, _ = ms(key, False, lo)
        d = (a - b) / b
        e = abs(a / b) * math.hypot(ea / a, eb / b) if not (math.isnan(ea) or math.isnan(eb)) else math.nan
        res.append((f"rotation changes {key.replace('mu_', 'μ_')} at μ = {lo:g} by", "nothing",
                    f"{100 * d:+.1f} ± {100 * e:.1f} %", abs(d) <= max(2 * e if not math.isnan(e) else 0, 0.1)))
    for mu, rot in ((lo, True), (lo, False), (hi, True), (hi, False)):
        modes = sorted(((ms(k, rot, mu)[0] / main_v0(rows, mu), n) for k, n, _ in MODES
                        if rot or k != "mean_abs_rolling"), reverse=True)
        order = " > ".join(n for _, n in modes)
        if mu == lo:
            paper = "sliding and rigid body dominant"
            # Dislocation equals sliding when almost every contact slides, so the two
            # dominant modes share the top three with it.
            ok = set(n for _, n in modes[:3]) >= {"sliding", "rigid body"}
        else:
            paper = "sliding negligible" + (", rolling small" if rot else ", rolling absent")
            slid = dict((n, v) for v, n in modes)["sliding"]
            ok = slid < 0.1 * modes[0][0]
        res.append((f"modes at μ = {mu:g}, {label(rot)}", paper, order + " (|V|/v0: " +
                    ", ".join(f"{v:.2g}" for v, _ in modes) + ")", ok))
    for mu in (lo, hi):
        for rot in (True, False):
            v0s = sorted({r["v0"] for r in rows if r["mu"] == mu})
            if len(v0s) < 2:
                continue
            fast = mean_over_seeds(rows, "mu_s", rot, mu, v0=v0s[-1])
            slow = mean_over_seeds(rows, "mu_s", rot, mu, v0=v0s[0])
            d = slow[0] / fast[0] - 1
            e = abs(slow[0] / fast[0]) * math.hypot(slow[1] / slow[0], fast[1] / fast[0]) \
                if not (math.isnan(slow[1]) or math.isnan(fast[1])) else math.nan
            res.append((f"halving v0 ({v0s[-1]:g} → {v0s[0]:g}) at μ = {mu:g}, {label(rot)}", "< 5 %",
                        f"{100 * d:+.1f} ± {100 * e:.1f} %", abs(d) < 0.05))
    for rot in (True, False):
        q = [x for x in quakes if x["rotation"] == rot]
        large = [x for x in q if x["relative_size"] >= 0.5]
        if large:
            compacting = sum(1 for x in large if x["compaction"] > 0) / len(large)
            res.append((f"quakes at μ = 0.5, {label(rot)}: drops of μ* with compaction",
                        "abrupt drop with sudden compaction",
                        f"{len(q)} drops ≥ 0.05 μ_s; of the {len(large)} ≥ 0.5 μ_s, {100 * compacting:.0f} % "
                        "compact the layer", compacting > 0.75))
    return res


def quarter_means(rows, rotation, mu):
    """Mean mu* over each quarter of the critical state's strain, averaged over the
    packings (mean, standard error per quarter): a trend would say the runs are not yet
    in their critical state. Empty without the runs' files."""
    per_run = []
    for r in rows:
        path = os.path.join(r["dir"], "run.h5")
        if not (r["ok"] and r["main"] and r["rotation"] == rotation and r["mu"] == mu and os.path.exists(path)):
            continue
        _, series = quake_catalogue.from_run(read_run(path))
        edges = np.linspace(series["shear_strain"][0], series["shear_strain"][-1], 5)
        which = np.clip(np.digitize(series["shear_strain"], edges) - 1, 0, 3)
        per_run.append([series["mu_eff"][which == q].mean() for q in range(4)])
    if len(per_run) < 2:
        return []
    a = np.array(per_run)
    return list(zip(a.mean(axis=0), a.std(axis=0, ddof=1) / math.sqrt(len(a))))


def energy_shares(run_dir):
    """Friction heat and viscous dissipation per unit of plate work over the critical state
    (nan without the run's file)."""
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
                if stopped else "") + "). Errors: standard errors over the packings.", ""]
    if wall:
        lines += [f"Wall time on this machine: the sweeps of the study {wall[0]} s, the field runs {wall[1]} s.", ""]
    lines += ["| what the paper states | paper | Gouge | agrees |", "|---|---|---|---|"]
    lines += [f"| {c} | {p} | {g} | {'—' if ok is None else 'yes' if ok else '**no**'} |" for c, p, g, ok in res]
    return "\n".join(lines) + "\n"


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
    wall = (a.wall_time, a.fields_wall_time) if a.wall_time is not None else None
    text = markdown(comparison(rows, quakes, size_rows), rows + size_rows, wall)
    with open(os.path.join(a.output, "reproduction.md"), "w") as f:
        f.write(text)
    if a.docs:
        replace_between_markers(a.docs, text)
    print(text)
    for name in ("test", "mu_mu", "modes_mu", "dfield", "slid_roll", "quakes"):
        path = os.path.join(a.output, name + ".png")
        if os.path.exists(path):
            print(path)


if __name__ == "__main__":
    main()
