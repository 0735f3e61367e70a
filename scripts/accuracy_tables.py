#!/usr/bin/python3
"""The error models of the DEM's knobs, from the study's tables (docs/accuracy.md).

    /usr/bin/python3 scripts/accuracy_tables.py [--runs DIR]

Reads docs/accuracy/{v0,time_step,cell_size,strain_length,preparation}.csv (written by
scripts/accuracy_study.py; the strain-length analysis also reads the long runs' series
under DIR/strain_length), and writes
  docs/accuracy/error_model.csv  the fitted models that `gouge advise` and `gouge dem`'s
                                 start-up warning read (compiled into gouge),
  docs/accuracy/*.png            the plots of docs/accuracy.md,
and writes the Markdown tables into docs/accuracy.md (between its markers).
"""
import argparse
import csv
import math
import os
import sys
from pathlib import Path

import numpy as np

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "python"))
import gouge  # noqa: E402

ROOT = Path(__file__).resolve().parent.parent
DOCS = ROOT / "docs" / "accuracy"
QUANTITIES = ("mu_s", "mu_h")
MODES = ("mean_abs_rolling", "mean_abs_dislocation", "mean_abs_sliding", "mean_abs_rigid_body")
CRITERION = 0.05  # the paper's: halving v0 changes mu_s by less than 5 %
PARETO = {}  # knob -> [(series, CPU s, |relative error|, its 1σ)]


def load(study):
    path = DOCS / f"{study}.csv"
    if not path.exists():
        return []
    rows = []
    with open(path) as f:
        for r in csv.DictReader(line for line in f if not line.startswith("#")):
            out = {}
            for k, v in r.items():
                try:
                    out[k] = float(v)
                except ValueError:
                    out[k] = v
            rows.append(out)
    return rows


def reliable(r):
    return r["status"] == "finished"


def weighted_line(x, y, s):
    """Weighted least squares y = a + b x: a, b, their errors, chi2, dof."""
    x, y, s = map(np.asarray, (x, y, s))
    w = 1 / s**2
    A = np.vstack([np.ones_like(x), x]).T
    cov = np.linalg.inv(A.T @ (A * w[:, None]))
    a, b = cov @ (A.T @ (w * y))
    chi2 = float(np.sum(w * (y - a - b * x) ** 2))
    dof = len(x) - 2
    # Errors scaled by the Birge ratio when the scatter exceeds the stated errors.
    scale = math.sqrt(max(1.0, chi2 / dof)) if dof > 0 else 1.0
    return a, b, math.sqrt(cov[0, 0]) * scale, math.sqrt(cov[1, 1]) * scale, chi2, dof


def mean_over_seeds(rows, key):
    """Mean of `key` over the rows and its error (the larger of the propagated and the seed scatter)."""
    v = np.array([r[key] for r in rows])
    e = np.array([r[key + "_err"] for r in rows]) if key + "_err" in rows[0] else np.zeros_like(v)
    m = float(v.mean())
    propagated = float(math.sqrt(np.sum(e**2)) / len(v))
    scatter = float(v.std(ddof=1) / math.sqrt(len(v))) if len(v) > 1 else 0.0
    return m, max(propagated, scatter)


def v0_models(model, md):
    rows = [r for r in load("v0") if reliable(r)]
    if not rows:
        return
    md.append("### Shear velocity: the quasi-static plateau\n")
    md.append("μ_s(I) fitted as μ_qs + c·I over all runs of a (μ, rotation) (weighted by their errors, "
              "Birge-scaled). *I*₅ % is where halving v0 changes μ_s by 5 % in that line (|c|·I/2 = 0.05 μ(I): "
              "I = μ_qs / (9c) for c > 0, μ_qs / (11|c|) for c < 0, with |c| + σ_c: the slope's upper bound); *halving* lists the measured change of μ_s when v0 is halved, from the "
              "fastest pair to the slowest (seed means, ±1σ).\n")
    md.append("| μ | rotation | μ_qs | c = dμ_s/dI | χ²/dof | I₅ % | v0 at I₅ % | halving v0: Δμ_s/μ_s (I of the faster) |")
    md.append("|---|---|---|---|---|---|---|---|")
    groups = sorted({(r["mu"], r["rotation"]) for r in rows})
    fig_data = []
    for mu, rot in groups:
        g = [r for r in rows if r["mu"] == mu and r["rotation"] == rot]
        for q in QUANTITIES:
            a, b, ea, eb, chi2, dof = weighted_line([r["inertial_number"] for r in g], [r[q] for r in g],
                                                    [r[q + "_err"] for r in g])
            model.append((q, mu, rot, "plateau", a, ea))
            model.append((q, mu, rot, "slope_per_inertial_number", b, eb))
            model.append((q, mu, rot, "plateau_fit_chi2_per_dof", chi2 / max(dof, 1), math.nan))
            if q == "mu_s":
                # |c| I / 2 = 0.05 (μ_qs + c I): μ_qs / (9c) for a rising line, μ_qs / (11|c|) for a
                # falling one; with the slope's upper 1σ bound |c| + σ_c, as `gouge advise` uses it.
                i5 = a / ((9 if b >= 0 else 11) * (abs(b) + eb))
                model.append((q, mu, rot, "inertial_number_5pct", i5, math.nan))
                per_v0 = sorted({r["v0"] for r in g}, reverse=True)
                means = {v: mean_over_seeds([r for r in g if r["v0"] == v], q) for v in per_v0}
                inertial = {v: np.mean([r["inertial_number"] for r in g if r["v0"] == v]) for v in per_v0}
                halving = []
                for fast, slow in zip(per_v0, per_v0[1:]):
                    if abs(fast / slow - 2) > 1e-9:
                        continue
                    (mf, ef), (ms, es) = means[fast], means[slow]
                    halving.append(f"{(mf - ms) / ms:+.3f}±{math.hypot(ef, es) / ms:.3f} ({inertial[fast]:.1e})")
                gap = np.mean([r["gap"] for r in g])
                v5 = i5 * gap / 4 * math.sqrt(1e-3) if math.isfinite(i5) else math.inf
                md.append(f"| {mu:g} | {rot} | {a:.4f}±{ea:.4f} | {b:.2f}±{eb:.2f} | {chi2 / max(dof, 1):.2f} | "
                          f"{i5:.2g} | {v5:.2g} | {'; '.join(halving)} |")
                fig_data.append((mu, rot, [inertial[v] for v in per_v0], [means[v] for v in per_v0], a, b))
                cpu = {v: np.mean([r["cpu_seconds"] for r in g if r["v0"] == v]) for v in per_v0}
                PARETO.setdefault("shear velocity", []).extend(
                    (f"μ = {mu:g} {'rot.' if rot == 'true' else 'non-rot.'}", cpu[v], abs(means[v][0] - a) / a,
                     means[v][1] / a) for v in per_v0)
        # The modes: |V| = A v0^p; p = 1 if the contact motion were all driven by the shear.
        for m in MODES:
            ok = [r for r in g if r[m] > 0]
            if len(ok) >= 3:
                p = np.polyfit(np.log([r["v0"] for r in ok]), np.log([r[m] for r in ok]), 1)
                model.append((m, mu, rot, "velocity_exponent", p[0], math.nan))
                # |V| = a v0 + b: the floor b that does not scale with the shear.
                a, b = np.polyfit([r["v0"] for r in ok], [r[m] for r in ok], 1)
                model.append((m, mu, rot, "floor_over_driven_at_5e-4", b / (a * 5e-4), math.nan))
    md.append("")
    mode_table(md, model, groups, "velocity_exponent",
               "Contact-motion modes against v0: the exponent p of |V| ∝ v0^p (1 if the motion at the "
               "contacts were all driven by the shear):\n")
    mode_table(md, model, groups, "floor_over_driven_at_5e-4",
               "The same fitted as |V| = a·v0 + b: the floor b against the shear-driven part a·v0 at the quick "
               "scene's v0 = 5e-4 (0 if all of the motion scaled with v0):\n")
    plot_v0(fig_data)


def mode_table(md, model, groups, term, caption):
    md.append(caption)
    md.append("| μ | rotation | " + " | ".join(m.replace("mean_abs_", "|V_") + "|" for m in MODES) + " |")
    md.append("|---|---|" + "---|" * len(MODES))
    for mu, rot in groups:
        values = {t[0]: t[4] for t in model if t[1] == mu and t[2] == rot and t[3] == term}
        md.append(f"| {mu:g} | {rot} | " + " | ".join(f"{values.get(m, math.nan):.2f}" for m in MODES) + " |")
    md.append("")


def plot_v0(data):
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    fig, axes = plt.subplots(1, 2, figsize=(10, 4), sharey=False)
    for mu, rot, inertial, means, a, b in data:
        ax = axes[0 if rot == "true" else 1]
        m = np.array([x[0] for x in means])
        e = np.array([x[1] for x in means])
        line = ax.errorbar(inertial, m / a, yerr=e / a, marker="o", capsize=2, label=f"μ = {mu:g}")
        ii = np.logspace(math.log10(min(inertial)), math.log10(max(inertial)), 50)
        ax.plot(ii, (a + b * ii) / a, "--", color=line[0].get_color(), lw=0.8)
    for ax, title in zip(axes, ("rotating", "non-rotating")):
        ax.set_xscale("log")
        ax.axhspan(0.95, 1.05, color="0.9", zorder=0)
        ax.set_xlabel("inertial number I")
        ax.set_ylabel("μ_s / μ_qs")
        ax.set_title(f"{title} (400 disks; band: ±5 %)")
        ax.legend(fontsize=8)
    fig.tight_layout()
    fig.savefig(DOCS / "v0_plateau.png", dpi=110)
    plt.close(fig)


def plot_pareto():
    """Error against CPU time, one panel per knob (docs/accuracy.md)."""
    if not PARETO:
        return
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    fig, axes = plt.subplots(1, len(PARETO), figsize=(5 * len(PARETO), 4))
    axes = np.atleast_1d(axes)
    for ax, (knob, points) in zip(axes, sorted(PARETO.items())):
        for series in sorted({p[0] for p in points}):
            sel = [p for p in points if p[0] == series]
            ax.errorbar([p[1] for p in sel], [p[2] for p in sel], yerr=[p[3] for p in sel], marker="o", ls="",
                        capsize=2, label=series)
        ax.set_xscale("log")
        ax.axhline(0.05, color="0.5", ls="--", lw=0.8)
        ax.axhline(0.02, color="0.5", ls=":", lw=0.8)
        ax.set_xlabel("CPU seconds per run (400 disks, strain 2)")
        ax.set_ylabel("|Δμ_s| / μ_s against the reference")
        ax.set_title(knob + (" (reference: μ_qs of the fit)" if knob == "shear velocity" else " (reference: finest)"))
        ax.legend(fontsize=7)
    fig.tight_layout()
    fig.savefig(DOCS / "pareto.png", dpi=110)
    plt.close(fig)


def time_step_models(model, md):
    rows = load("time_step")
    if not rows:
        return
    md.append("### Time step\n")
    md.append("Two seeds per step; Δμ_s against the finest step of the same (μ, rotation) (seed means, ±1σ); "
              "the CPU time is the whole run's (preparation included).\n")
    md.append("| μ | rotation | t_n/dt | status | energy residual | μ_s | Δμ_s/μ_s vs finest | CPU s |")
    md.append("|---|---|---|---|---|---|---|---|")
    coarsest = []
    for mu, rot in sorted({(r["mu"], r["rotation"]) for r in rows}):
        g = [r for r in rows if r["mu"] == mu and r["rotation"] == rot]
        fractions = sorted({r["contact_duration_over_dt"] for r in g})
        ok = lambda f: [r for r in g if r["contact_duration_over_dt"] == f and reliable(r)]
        finest = ok(fractions[-1])
        if not finest:
            continue
        ref, ref_err = mean_over_seeds(finest, "mu_s")
        accurate = fractions[-1]
        for f in fractions:
            sel = [r for r in g if r["contact_duration_over_dt"] == f]
            good = ok(f)
            statuses = ", ".join(sorted({r["status"].split(":")[0] for r in sel}))
            cpu = np.mean([r["cpu_seconds"] for r in sel])
            if good:
                m, e = mean_over_seeds(good, "mu_s")
                res = np.mean([r["energy_residual"] for r in good])
                d = (m - ref) / ref
                de = math.hypot(e, ref_err) / ref
                md.append(f"| {mu:g} | {rot} | {f:g} | {statuses} | {res:.2e} | {m:.4f}±{e:.4f} | "
                          f"{d:+.3f}±{de:.3f} | {cpu:.1f} |")
                PARETO.setdefault("time step", []).append(
                    (f"μ = {mu:g} {'rot.' if rot == 'true' else 'non-rot.'}", cpu, abs(d), de))
                # Accurate: the audit well inside its bound, μ_s within 2σ of the finest.
                if abs(res) < 0.002 and abs(d) < 2 * de and f < accurate:
                    accurate = f
            else:
                md.append(f"| {mu:g} | {rot} | {f:g} | {statuses} | — | — | — | {cpu:.1f} |")
        model.append(("all", mu, rot, "accurate_steps_per_contact", accurate, math.nan))
        coarsest.append(accurate)
    if coarsest:
        # Every scene: the finest of the groups' coarsest accurate steps.
        model.append(("all", math.nan, "", "accurate_steps_per_contact", max(coarsest), math.nan))
    md.append("")


def cost_models(model, md):
    rows = [r for study in ("v0", "time_step", "cell_size", "strain_length", "preparation") for r in load(study)
            if reliable(r) and r["cpu_seconds"] > 0]
    if not rows:
        return
    rates = []
    prep = []
    for r in rows:
        particles = r["disks"] * 1.095  # the plates add about 38 disks to 400 (9.5 %)
        rates.append(r["steps"] * particles / r["cpu_seconds"])
        dt = r.get("dt") if isinstance(r.get("dt"), float) else 0.05
        v0 = r["v0"] if isinstance(r.get("v0"), float) else 5e-4
        strain = r["shear_strain"] if isinstance(r.get("shear_strain"), float) else 2.0
        shear_steps = strain * r["gap"] / (2 * v0 * dt)
        prep.append((r["disks"], dt, max(0.0, r["steps"] - shear_steps)))
    rate = float(np.median(rates))
    model.append(("all", math.nan, "", "particle_steps_per_cpu_second", rate,
                  float(np.percentile(rates, 84) - np.percentile(rates, 16)) / 2))
    at_default = [p for n, dt, p in prep if n == 400 and abs(dt - 0.05) < 1e-9]
    if at_default:
        model.append(("all", math.nan, "", "preparation_time", float(np.median(at_default)) * 0.05, math.nan))
    md.append(f"Cost model: {rate:.3g} particle-steps per CPU second (median of {len(rows)} runs, 16–84 % "
              f"spread ±{(np.percentile(rates, 84) - np.percentile(rates, 16)) / 2:.2g}); the preparation "
              f"(compression and relaxation) of the 400-disk cell takes a model time of "
              f"{float(np.median(at_default)) * 0.05 if at_default else math.nan:.3g}.\n")


def strain_length_models(model, md, runs):
    long_runs = sorted((runs / "strain_length").glob("long_s*/run.h5"))
    series = []
    for path in long_runs:
        try:
            run = gouge.read_run(path)
        except gouge.FormatError:
            continue  # not written yet, or cut off: the runs that finished are the table
        if not run.status.startswith("finished"):
            continue
        start = float(run["summary"].attrs["critical_state_start_strain"])
        strain, mu = (run.series(k, gouge.Stage.SHEAR) for k in ("shear_strain", "mu_eff"))
        keep = strain >= start
        series.append((strain[keep], mu[keep]))
    if not series:
        return
    md.append("### Strain averaged: statistical error against its length\n")
    md.append("The long runs (shear strain 10, 400 disks, μ = 0.5, rotating) cut into windows of strain Δγ; "
              "the scatter of the window means is the error a run of that length has. The block-average "
              "estimate of one window (what `gouge dem` reports) is beside it.\n")
    md.append("| Δγ | windows | scatter of window means / μ_s | block estimate / μ_s | √Δγ × scatter / μ_s |")
    md.append("|---|---|---|---|---|")
    coefficients, underestimate = [], 1.0
    for width in (0.25, 0.5, 1.0, 2.0, 4.0):
        means, estimates = [], []
        for strain, mu in series:
            k0 = 0
            while True:
                sel = (strain >= strain[0] + k0 * width) & (strain < strain[0] + (k0 + 1) * width)
                if strain[0] + (k0 + 1) * width > strain[-1]:
                    break
                x = mu[sel]
                means.append(x.mean())
                estimates.append(gouge.block_average(x)[1])
                k0 += 1
        if len(means) < 3:
            continue
        overall = np.mean(np.concatenate([m for _, m in series]))
        scatter = float(np.std(means, ddof=1)) / overall
        estimate = float(np.mean(estimates)) / overall
        coefficients.append(scatter * math.sqrt(width))
        if width == 2.0:
            underestimate = scatter / estimate
        md.append(f"| {width:g} | {len(means)} | {scatter:.4f} | {estimate:.4f} | {scatter * math.sqrt(width):.4f} |")
    md.append("")
    if coefficients:
        model.append(("mu_s", 0.5, "true", "relative_scatter_sqrt_strain_400", float(np.median(coefficients)),
                      float(np.std(coefficients))))
        # The block-average errors that runs report (and that the statistics model is
        # built from) fall short of the true scatter: by this factor at Δγ = 2.
        model.append(("all", math.nan, "", "block_error_underestimate", underestimate, math.nan))
        # Correlation strain of μ*: (error² × n / variance) × sample spacing.
        strain, mu = series[0]
        spacing = float(np.median(np.diff(strain)))
        tau = (gouge.block_average(mu)[1] ** 2 * len(mu) / np.var(mu)) * spacing / 2
        model.append(("mu_s", 0.5, "true", "correlation_strain", tau, math.nan))
        md.append(f"Correlation strain of μ* (integrated, from the block-average error of the longest run): "
                  f"{tau:.3g}.\n")


def stat_models(model, md):
    """The relative error of μ_s per √(strain averaged × N/400), from every reliable run."""
    rows = [r for r in load("v0") if reliable(r)]
    for mu, rot in sorted({(r["mu"], r["rotation"]) for r in rows}):
        g = [r for r in rows if r["mu"] == mu and r["rotation"] == rot]
        c = [r["mu_s_err"] / r["mu_s"] * math.sqrt((2 - r["critical_state_start_strain"]) * r["disks"] / 400)
             for r in g]
        model.append(("mu_s", mu, rot, "relative_error_sqrt_strain_400", float(np.median(c)), float(np.std(c))))
        c = [r["mu_h_err"] / r["mu_h"] * math.sqrt((2 - r["critical_state_start_strain"]) * r["disks"] / 400)
             for r in g]
        model.append(("mu_h", mu, rot, "relative_error_sqrt_strain_400", float(np.median(c)), float(np.std(c))))


def size_models(model, md):
    rows = [r for r in load("cell_size") if reliable(r)]
    if not rows:
        return
    md.append("### Cell size: the finite-size bias\n")
    md.append("μ = 0.5, rotating, v0 = 5e-4, shear strain 2, the cell's aspect kept (L = 40 √(N/400)); "
              "Δ against the largest cell (seed means, ±1σ). The error coefficient is μ_s's relative error "
              "× √(strain averaged); if the error fell as 1/√N it would halve from 400 to 1600 disks.\n")
    md.append("| disks | seeds | μ_s | Δμ_s/μ_s vs largest | error coefficient | CPU s per run |")
    md.append("|---|---|---|---|---|---|")
    sizes = sorted({r["disks"] for r in rows})
    ref, ref_err = mean_over_seeds([r for r in rows if r["disks"] == sizes[-1]], "mu_s")
    for n in sizes:
        g = [r for r in rows if r["disks"] == n]
        m, e = mean_over_seeds(g, "mu_s")
        coeff = np.median([r["mu_s_err"] / r["mu_s"] * math.sqrt(2 - r["critical_state_start_strain"]) for r in g])
        d, de = (m - ref) / ref, math.hypot(e, ref_err) / ref
        cpu = np.mean([r["cpu_seconds"] for r in g])
        md.append(f"| {n:g} | {len(g)} | {m:.4f}±{e:.4f} | {d:+.3f}±{de:.3f} | {coeff:.4f} | {cpu:.0f} |")
        model.append(("mu_s", 0.5, "true", f"size_bias_{int(n)}", d, de))
    md.append("")


def preparation_models(model, md):
    rows = [r for r in load("preparation") if reliable(r)]
    if not rows:
        return
    md.append("### Preparation\n")
    md.append("| preparation viscosity | relaxation kinetic energy | seeds | μ_s | start of the critical state (strain) | CPU s |")
    md.append("|---|---|---|---|---|---|")
    for eta, ke in sorted({(r["preparation_viscosity"], r["relaxation_kinetic_energy"]) for r in rows}):
        g = [r for r in rows if r["preparation_viscosity"] == eta and r["relaxation_kinetic_energy"] == ke]
        m, e = mean_over_seeds(g, "mu_s")
        start = np.mean([r["critical_state_start_strain"] for r in g])
        cpu = np.mean([r["cpu_seconds"] for r in g])
        md.append(f"| {eta:g} | {ke:g} | {len(g)} | {m:.4f}±{e:.4f} | {start:.2f} | {cpu:.0f} |")
    md.append("")


def global_terms(model):
    """What every scene shares: the measured ranges, the start of the critical state, the packing."""
    v0 = [r for r in load("v0") if reliable(r)]
    if v0:
        model.append(("all", math.nan, "", "inertial_number_min", min(r["inertial_number"] for r in v0), math.nan))
        model.append(("all", math.nan, "", "inertial_number_max", max(r["inertial_number"] for r in v0), math.nan))
    sizes = sorted({r["disks"] for r in load("cell_size") if reliable(r)} | {r["disks"] for r in v0})
    for n in sizes:
        model.append(("all", math.nan, "", "measured_disks", n, math.nan))
    everything = [r for s in ("v0", "time_step", "cell_size", "preparation") for r in load(s) if reliable(r)]
    if everything:
        model.append(("all", math.nan, "", "critical_state_start_strain",
                      float(np.percentile([r["critical_state_start_strain"] for r in everything], 84)), math.nan))
        # Radii uniform in [0.5, 1.5] R0: <r^2> = (1.5^3 - 0.5^3) / 3.
        r2 = (1.5**3 - 0.5**3) / 3
        phi = [r["disks"] * math.pi * r2 / (40 * math.sqrt(r["disks"] / 400) * r["gap"]) for r in everything]
        model.append(("all", math.nan, "", "solid_fraction", float(np.median(phi)), float(np.std(phi))))


def output_cost_models(model, md):
    rows = [r for r in load("output_cost") if reliable(r)]
    if not rows:
        return
    md.append("### What a scene pays for\n")
    md.append("The 400-disk cell at the quick scene's settings (shear strain 2, two seeds), with one output "
              "switched; the trajectory does not depend on any of them (μ_s is compared with the baseline's "
              "of the same seed: 'same' means equal to the last digit stored).\n")
    md.append("| output | CPU s (mean) | against the baseline | μ_s as the baseline's |")
    md.append("|---|---|---|---|")
    base = {r["seed"]: r for r in rows if r["output"] == "baseline"}
    base_cpu = np.mean([r["cpu_seconds"] for r in base.values()]) if base else math.nan
    for name in ("baseline", "no_kinematics", "samples_100", "snapshots_50", "snapshots_50_vtk"):
        g = [r for r in rows if r["output"] == name]
        if not g:
            continue
        cpu = np.mean([r["cpu_seconds"] for r in g])
        same = all(r["seed"] in base and r["mu_s"] == base[r["seed"]]["mu_s"] for r in g)
        md.append(f"| {name} | {cpu:.2f} | {cpu / base_cpu:.3f} | {'same' if same else 'differs'} |")
    md.append("")


def main():
    a = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    a.add_argument("--runs", default=str(ROOT / "runs" / "accuracy"))
    o = a.parse_args()
    model, md = [], []
    v0_models(model, md)
    time_step_models(model, md)
    stat_models(model, md)
    strain_length_models(model, md, Path(o.runs))
    size_models(model, md)
    preparation_models(model, md)
    output_cost_models(model, md)
    cost_models(model, md)
    global_terms(model)
    plot_pareto()
    out = DOCS / "error_model.csv"
    with open(out, "w") as f:
        f.write("# made by: /usr/bin/python3 scripts/accuracy_tables.py (from docs/accuracy/*.csv)\n")
        f.write("quantity,mu,rotation,term,value,error\n")
        for q, mu, rot, term, value, error in model:
            f.write(f"{q},{'' if mu != mu else f'{mu:g}'},{rot},{term},{value:.6g},{error:.6g}\n")
    text = "\n".join(md)
    print(text)
    # The tables of docs/accuracy.md live between these markers and are only written here.
    doc = ROOT / "docs" / "accuracy.md"
    begin, end = "<!-- tables: made by scripts/accuracy_tables.py -->", "<!-- end of the tables -->"
    if doc.exists():
        page = doc.read_text()
        if begin in page and end in page:
            head, rest = page.split(begin, 1)
            _, tail = rest.split(end, 1)
            doc.write_text(head + begin + "\n\n" + text + "\n" + end + tail)


if __name__ == "__main__":
    main()
