#!/usr/bin/python3
"""The paper's figure scripts on synthetic runs with known values: the quake catalogue
finds the drops it was given, the plotted means are the stored ones, the comparison
finds the crossings of mu_s = mu that were built in, its one rule (agrees) decides as
stated, and every claim is shown for both cells with the tolerance that judged it.

usage: test_paper_figures.py SOURCE_DIR
"""
import csv
import math
import os
import sys
import tempfile

import h5py
import numpy as np

sys.path.insert(0, os.path.join(sys.argv[1], "scripts"))
sys.path.insert(0, os.path.join(sys.argv[1], "python"))
sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from checks import check, finish  # noqa: E402
import gouge  # noqa: E402
import paper_figures  # noqa: E402
import quakes  # noqa: E402


# The one rule: within 2σ (Gouge's error, with the paper's in quadrature) or 10 %.
ok, tol = paper_figures.agrees(1.15, 0.1, 1.0)
check(ok and "2σ = 0.2" in tol and "10 % = 0.1" in tol, f"inside 2σ, outside 10 %: agrees ({tol})")
ok, tol = paper_figures.agrees(1.08, 0.01, 1.0)
check(ok, f"inside 10 %, outside 2σ: agrees ({tol})")
check(not paper_figures.agrees(1.3, 0.05, 1.0)[0] and not paper_figures.agrees(0.7, 0.05, 1.0)[0],
      "outside both, above or below: does not agree")
ok, tol = paper_figures.agrees(1.25, 0.09, 1.0, 0.12)
check(ok and not paper_figures.agrees(1.25, 0.09, 1.0)[0] and "2σ = 0.3" in tol and "0.12" in tol,
      f"the paper's error in quadrature: 2 hypot(0.09, 0.12) = 0.3 covers 0.25, Gouge's alone does not ({tol})")
check(paper_figures.agrees(1.08, math.nan, 1.0)[0] and not paper_figures.agrees(1.15, math.nan, 1.0)[0]
      and "no σ" in paper_figures.agrees(1.08, math.nan, 1.0)[1], "without an error only the 10 % is left")
check(not paper_figures.agrees(math.nan, 0.1, 1.0)[0], "a missing value does not agree")
check(paper_figures.at_least(5e3, 100, 1e3)[0] and paper_figures.at_least(950, 1, 1e3)[0]
      and not paper_figures.at_least(500, 10, 1e3)[0], "a lower bound: met above it, else by the rule")


def energy_run(path, heat, viscous):
    """A run.h5 whose critical state turns a plate work of 1 into `heat` and `viscous`."""
    os.makedirs(os.path.dirname(path), exist_ok=True)
    n = 11
    with h5py.File(path, "w") as f:
        f.attrs["format"] = gouge.FORMATS["run"]
        f.create_group("summary").attrs["critical_state_start_strain"] = 0.0
        ts = f.create_group("timeseries")
        ts["stage"] = np.full(n, int(gouge.Stage.SHEAR), dtype=np.int64)
        ramp = np.linspace(0, 1, n)
        for name, total in (("shear_strain", 1.0), ("mu_eff", 0.3), ("heat", heat), ("viscous_dissipation", viscous),
                            ("drive_work", 1.0), ("load_work", 0.0)):
            ts[name] = total * ramp


def sawtooth():
    """mu*(t): linear rises of 0.1 over 50 samples, then drops of known sizes over 3
    samples, with noise far below the tolerance; e compacts by 0.01 in each drop."""
    sizes = [0.08, 0.2, 0.05, 0.3, 0.02]  # 0.02 is below the 5 % threshold of mu_s = 0.5
    mu, e = [], []
    level, void = 0.45, 0.2
    for s in sizes:
        for k in range(1, 51):
            mu.append(level + 0.1 * k / 50)
            e.append(void + 0.0002 * k)
        top = mu[-1]
        void = e[-1]
        for k in range(1, 4):
            mu.append(top - s * k / 3)
            e.append(void - 0.01 * k / 3)
        level, void = mu[-1], e[-1]
    n = len(mu)
    rng = np.random.default_rng(1)
    mu = np.array(mu) + rng.normal(0, 1e-5, n)
    return np.arange(n, dtype=float), np.linspace(0, 1, n), mu, np.array(e), np.cumsum(np.ones(n)), np.ones(n), sizes


t, strain, mu, e, heat, ae, sizes = sawtooth()
cat = quakes.catalogue(t, strain, mu, e, heat, ae, mu_s=0.5)
found = [round(q["size"], 3) for q in cat]
want = [s for s in sizes if s >= 0.05 * 0.5]
check(len(cat) == len(want) and np.allclose(found, want, atol=2e-3),
      f"quake catalogue: sizes {found} == {want} (the 0.02 drop below the threshold left out)")
check(all(abs(q["compaction"] - 0.01) < 1e-9 and q["duration"] == 3 for q in cat),
      "each quake compacts by the 0.01 built in, over its 3 samples")
# A drop of 0.2 interrupted by a rise of 0.001 (below the tolerance of 0.005 mu_s) is one
# quake; without the tolerance it is two.
broken = np.array([0.6, 0.55, 0.5, 0.45, 0.451, 0.4, 0.35, 0.4, 0.5])
n = len(broken)
args = (np.arange(n, dtype=float), np.linspace(0, 1, n), broken, np.zeros(n), np.zeros(n), np.ones(n))
one = quakes.catalogue(*args, mu_s=0.5)
two = quakes.catalogue(*args, mu_s=0.5, tolerance=0.0)
check(len(one) == 1 and abs(one[0]["size"] - 0.25) < 1e-12, f"a rise below the tolerance does not end a quake: {one}")
check(len(two) == 2, f"without the tolerance the same drop is two quakes: {two}")

# The catalogue of a run.h5 (read with gouge.read_run): the sawtooth as the shear stage,
# after preparation rows whose own drops must not count.
with tempfile.TemporaryDirectory() as d:
    path = os.path.join(d, "run.h5")
    prep = 3
    with h5py.File(path, "w") as f:
        f.attrs["format"] = gouge.FORMATS["run"]
        summary = f.create_group("summary")
        summary.attrs["mu_s"] = 0.5
        summary.attrs["critical_state_start_strain"] = 0.0
        ts = f.create_group("timeseries")
        stage = [gouge.Stage.COMPRESSION] * prep + [gouge.Stage.SHEAR] * len(t)
        ts["stage"] = np.array(stage, dtype=np.int64)
        for name, values, before in (("time", t, -1.0), ("shear_strain", strain, 0.0), ("mu_eff", mu, 9.0),
                                     ("void_ratio", e, 0.3), ("heat", heat, 0.0), ("acoustic_emission", ae, 1.0)):
            ts[name] = np.concatenate([before * np.arange(prep, 0, -1), values])
    from_run, series = quakes.from_run(gouge.read_run(path))
    check(from_run == cat and np.array_equal(series["mu_eff"], mu),
          f"from_run: the shear stage's catalogue, {len(from_run)} quakes as of the series")

# Fig. quake on a run.h5 of a non-rotating shear stage: mu* rises slowly with small
# drops (4 % of mu_s, below the threshold), and one drop of 0.3 over 4 samples at a
# planted sample, while e compacts by 0.02 and the heat rate jumps. The critical state
# starts at strain 0.1, after preparation rows: the event's samples are found through the
# catalogue's indices of the critical-state series.
with tempfile.TemporaryDirectory() as d:
    path = os.path.join(d, "run.h5")
    n, planted, prep, dt, t_c = 400, 275, 5, 2.0, 1000.0
    k = np.arange(n)
    mu_q = 0.49 + 0.0004 * (k % 50)  # drops of 0.0196 every 50 samples: below 5 % of mu_s
    e_q = 0.2 + 1e-5 * k
    drop = (k > planted) & (k <= planted + 4)
    mu_q[k > planted] -= 0.3 * np.minimum(k[k > planted] - planted, 4) / 4
    e_q[k > planted] -= 0.02 * np.minimum(k[k > planted] - planted, 4) / 4
    power = np.where(drop, 5.0, 1.0) * 0.5 * 1e-3 * 20  # L p0 v0 = 20 * 1e-3 * 0.5: rate 5 in the drop
    with h5py.File(path, "w") as f:
        f.attrs["format"] = gouge.FORMATS["run"]
        summary = f.create_group("summary")
        summary.attrs["mu_s"] = 0.5
        summary.attrs["critical_state_start_strain"] = 0.1
        ts = f.create_group("timeseries")
        for name, value in (("t_c", t_c), ("h0", 20 * 1e-3 * 0.5 * t_c), ("shear_velocity", 0.5), ("rotation", 0)):
            ts.attrs[name] = value
        ts["stage"] = np.array([gouge.Stage.RELAXATION] * prep + [gouge.Stage.SHEAR] * n, dtype=np.int64)
        shear = {"time": 100.0 + dt * k, "shear_strain": np.linspace(0, 1, n), "mu_eff": mu_q, "void_ratio": e_q,
                 "power": power, "heat": np.cumsum(power) * dt, "acoustic_emission": np.ones(n),
                 "mean_abs_rolling": np.zeros(n), "mean_abs_dislocation": np.full(n, 0.1),
                 "mean_abs_sliding": np.where(drop, 0.05, 0.01), "mean_abs_rigid_body": np.full(n, 0.2)}
        for name, values in shear.items():
            ts[name] = np.concatenate([np.full(prep, values[0]), values])
    q = paper_figures.fig_quake(path, d, mu=0.5)
    check(q is not None and abs(q["time"] - (100.0 + dt * planted)) <= dt and abs(q["size"] - 0.3) < 0.02
          and abs(q["compaction"] - 0.02) < 1e-3,
          f"fig_quake: the planted drop at t = {100.0 + dt * planted:g} found within one sample: {q}")
    check(os.path.getsize(os.path.join(d, "quake_event.png")) > 0, "quake_event.png written")
    with open(os.path.join(d, "quake_event.csv")) as f:
        reader = csv.DictReader(f)
        event = list(reader)
    check(tuple(reader.fieldnames) == paper_figures.QUAKE_COLUMNS, f"quake_event.csv columns {reader.fieldnames}")
    inside = [int(r["sample"]) for r in event if r["in_quake"] == "1"]
    samples = [int(r["sample"]) for r in event]
    check(samples == list(range(samples[0], samples[-1] + 1)) and samples[0] < planted < planted + 4 < samples[-1],
          f"every sample of the window, {samples[0]}..{samples[-1]}, around the planted drop")
    check(inside and abs(inside[0] - planted) <= 1 and abs(inside[-1] - (planted + 4)) <= 1,
          f"the quake's samples {inside[:1]}..{inside[-1:]} are the planted ones {planted}..{planted + 4}")
    row0 = next(r for r in event if int(r["sample"]) == inside[0])
    mid = next(r for r in event if int(r["sample"]) == planted + 2)
    check(abs(float(row0["t_over_t_c"])) < 1e-12 and abs(float(mid["power_over_p0_L_v0"]) - 5) < 1e-9
          and abs(float(mid["mean_abs_sliding_over_v0"]) - 0.1) < 1e-12 and float(mid["mean_abs_rolling_over_v0"]) == 0,
          "time from the start in t_c; the heat rate over L p0 v0 and the modes over v0 as stored")

# A synthetic study: mu_s(mu) = 0.1 + 0.3 * mu / (mu + 0.5) for rotating disks (below
# mu between the crossings 0.1 + 0.3 mu / (mu + 0.5) = mu), five packings offset by
# known amounts, so the mean and its error are known exactly.
with tempfile.TemporaryDirectory() as d:
    study = os.path.join(d, "study")
    os.makedirs(study)
    mus = [1e-4, 0.01, 0.1, 0.3, 0.5, 1, 2, 8]
    offsets = [-0.02, -0.01, 0.0, 0.01, 0.02]
    rows = []
    k = 0
    for mu_ in mus:
        for rot in ("true", "false"):
            for seed, off in enumerate(offsets, 1):
                base = 0.1 + 0.3 * mu_ / (mu_ + 0.5) if rot == "true" else 0.1 + 1.4 * mu_ / (mu_ + 0.3)
                rows.append({"run": f"run_{k:04d}", "Material/Friction coefficient": mu_,
                             "Loading/Shear velocity": 1e-3, "Material/Rotation": rot, "Cell/Seed": seed,
                             "status": "finished", "mu_s": base + off, "mu_s_err": 0.01,
                             "mu_h": base * 0.9, "mu_h_err": 0.01, "energy_residual": 1e-4,
                             "critical_state_start_strain": 0.1, "mean_abs_rolling": 1e-4 if rot == "true" else 0,
                             "mean_abs_dislocation": 3e-4, "mean_abs_sliding": 2e-4 / (1 + mu_),
                             "mean_abs_rigid_body": 4e-4})
                k += 1
    rows.append(dict(rows[0], run=f"run_{k:04d}", status="unstable: a synthetic stop", mu_s=99.0))
    with open(os.path.join(study, "summary.csv"), "w", newline="") as f:
        w = csv.DictWriter(f, fieldnames=list(rows[0].keys()))
        w.writeheader()
        w.writerows(rows)
    study_rows = paper_figures.read_study(study)
    table = paper_figures.fig_mu_mu(study_rows, d)
    check(os.path.exists(os.path.join(d, "mu_mu.png")), "mu_mu.png written")
    m = next(x for x in table if x["quantity"] == "mu_s" and x["rotation"] and x["mu"] == 0.5)
    want = 0.1 + 0.3 * 0.5 / 1.0
    want_err = np.std(offsets, ddof=1) / math.sqrt(5)
    check(abs(m["mean"] - want) < 1e-12 and abs(m["error"] - want_err) < 1e-12 and m["packings"] == 5,
          f"plotted mean mu_s at mu = 0.5 {m['mean']:.6f} ± {m['error']:.6f} == {want:.6f} ± {want_err:.6f}")
    m0 = next(x for x in table if x["quantity"] == "mu_s" and x["rotation"] and x["mu"] == 1e-4)
    check(m0["packings"] == 5 and m0["mean"] < 1, "the stopped run (mu_s = 99) is not in the mean")
    with open(os.path.join(d, "mu_mu.csv")) as f:
        stored = [r for r in csv.DictReader(f) if r["quantity"] == "mu_s" and r["mu"] == "0.5" and r["rotation"] == "True"]
    check(len(stored) == 1 and abs(float(stored[0]["mean"]) - want) < 1e-12, "mu_mu.csv holds the plotted mean")
    modes = paper_figures.fig_modes_mu(study_rows, d)
    r = next(x for x in modes if x["mode"] == "sliding" and not x["rotation"] and x["mu"] == 1)
    check(abs(r["mean_over_v0"] - 2e-4 / 2 / 1e-3) < 1e-12, "modes_mu plots <|V|>/v0 of the stored means")
    check(not any(x["mode"] == "rolling" and not x["rotation"] for x in modes), "no rolling panel without rotation")
    # Crossings of 0.1 + 0.3 mu / (mu + 0.5) = mu: mu^2 + 0.5 mu - 0.1 mu - 0.05 - 0.3 mu = 0.
    roots = sorted(np.roots([1, 0.5 - 0.1 - 0.3, -0.05]).real)
    c = paper_figures.crossings(study_rows, True)
    check(len(c) == 1 and abs(math.log(c[0] / roots[1])) < 0.25,
          f"rotating crossing of mu_s = mu at {c} (exact {roots[1]:.3f}, linear in log mu between samples)")
    c_err = paper_figures.crossings_with_error(study_rows, True)
    check(len(c_err) == 1 and 0 < c_err[0][1] < 0.1 * c_err[0][0], f"the crossing has an error: {c_err}")
    # The dashed mu_s = mu on the log-x axis: a dense grid over the whole axis, not two points.
    fig, ax = paper_figures.plt.subplots()
    ax.set_xscale("log")
    paper_figures.identity_line(ax, study_rows, "x")
    x_line = ax.lines[-1].get_xdata()
    check(len(x_line) >= 200 and np.allclose([x_line[0], x_line[-1]], ax.get_xlim()),
          f"the line mu_s = mu through {len(x_line)} points over the axis {ax.get_xlim()}")
    paper_figures.plt.close(fig)
    # v0 bands of modes_mu: a change of v0 between neighbouring mu is a band's end.
    fake = [{"mu": mu_, "v0": v, "main": True} for mu_, v in ((0.1, 2e-3), (0.3, 1e-3), (0.5, 1e-3), (8, 5e-4))]
    bands = paper_figures.v0_bands(fake)
    check([b[2] for b in bands] == [2e-3, 1e-3, 5e-4] and abs(bands[1][0] - math.sqrt(0.03)) < 1e-12
          and abs(bands[2][0] - math.sqrt(4)) < 1e-12, f"v0 bands {bands}")
    # Friction heat / viscous dissipation 100 on average (90 to 110) at rotating mu = 0.5,
    # the only runs with files: the smallest ratio over mu, far below the paper's 1e3.
    ratios = [90, 95, 100, 105, 110]
    for r, ratio in zip(paper_figures.main_runs(study_rows, True, 0.5), ratios):
        energy_run(os.path.join(r["dir"], "run.h5"), 0.9, 0.9 / ratio)
    res = paper_figures.comparison(study_rows, [])
    window = next(x for x in res if x[0].startswith("window"))
    # Non-rotating 0.1 + 1.4 mu / (mu + 0.3) = mu above 1 at mu^2 - 1.2 mu - 0.03 = 0.
    upper = max(np.roots([1, 0.3 - 0.1 - 1.4, -0.03]).real)
    c_non = paper_figures.crossings(study_rows, False)
    check(len(c_non) == 1 and abs(math.log(c_non[0] / upper)) < 0.25,
          f"non-rotating crossing at {c_non} (exact {upper:.3f})")
    check(f"{c[0]:.2g} < μ < {c_non[0]:.2g}" == window[2], f"the window's ends are the two crossings: {window[2]}")
    text = paper_figures.markdown(res, study_rows, (10, 2))
    check("1 stopped" in text and "| what the paper states | paper | Gouge | agrees | tolerance |" in text,
          "the table names the stopped run and has a tolerance column")
    check(all(len(x) == 5 and isinstance(x.tolerance, str) and x.tolerance.strip() for x in res),
          f"every one of the {len(res)} rows has a tolerance text")
    body = [line for line in text.splitlines() if line.startswith("| ") and "what the paper states" not in line]
    check(len(body) == len(res) and all(line.replace("\\|", "").count("|") == 6 for line in body),
          "every table row has five cells: the bars of |V| and |Δ| are escaped")

    def row(claim, cell="400 disks"):
        found = [x for x in res if x.claim.startswith(claim) and x.claim.split("; ")[-1].startswith(cell)]
        check(len(found) == 1, f"one row '{claim}' for {cell}: {[x.claim for x in found]}")
        return found[0] if found else paper_figures.Row("", "", "", None, "")

    def rot_mean(key, mu):
        return paper_figures.mean_over_seeds(study_rows, key, True, mu)

    # The concluding remarks' numbers at the study's mu nearest 0.6 (0.5 here) and 0.9 (1),
    # and mu_h about 0.25 at mu = 0.5: each judged by the rule on the synthetic means.
    for key, name, target, mu_, paper in (("mu_s", "μ_s", 0.6, 0.5, 0.30), ("mu_s", "μ_s", 0.9, 1, 0.35),
                                          ("mu_h", "μ_h", 0.6, 0.5, 0.28), ("mu_h", "μ_h", 0.9, 1, 0.22)):
        m, e, _ = rot_mean(key, mu_)
        x = row(f"{name} at μ = {target:g} (the study's nearest μ = {mu_:g}), rotating")
        check(x.gouge == paper_figures.fmt(m, e) and x.ok == paper_figures.agrees(m, e, paper)[0]
              and x.tolerance == paper_figures.agrees(m, e, paper)[1], f"{x.claim}: {x.gouge}, {x.ok}, {x.tolerance}")
    m, e, _ = rot_mean("mu_h", 0.5)
    x = row("μ_h at μ = 0.5, rotating")
    check(x.gouge == paper_figures.fmt(m, e) and x.ok == paper_figures.agrees(m, e, 0.25)[0], f"{x.claim}: {x.gouge}")
    for claim in ("μ_h > μ at small μ, rotating", "μ_h > μ at small μ, non-rotating",
                  "μ_h < μ at large μ, rotating", "μ_h < μ at large μ, non-rotating"):
        x = row(claim)
        check(x.ok is True and x.tolerance.startswith("mean μ_h"), f"{x.claim}: {x.gouge} ({x.tolerance})")
    x = row("friction heat / viscous dissipation in the critical state, rotating")
    want = paper_figures.fmt(float(np.mean(ratios)), float(np.std(ratios, ddof=1) / math.sqrt(5)))
    check(x.gouge.startswith(f"{want} at μ = 0.5") and x.ok is False and x.tolerance.startswith("≥ 1000"),
          f"the three orders of magnitude as a number: {x.gouge} ({x.tolerance})")
    x = row("friction heat / viscous dissipation in the critical state, non-rotating")
    check(x.gouge == "no run.h5 files" and x.ok is None, f"without the runs' files: {x.gouge}")
    # Without runs on the paper's cell each claim still has its row there, "not run".
    paper_cell = [x for x in res if x.claim.endswith("1600 disks (the paper's cell)")]
    check(paper_cell and all(x.gouge == "not run" and x.ok is None for x in paper_cell),
          f"no paper's cell: its {len(paper_cell)} rows say 'not run'")
    for cell in ("400 disks", "1600 disks"):
        row("μ_s as μ → ∞, rotating", cell)
        row("μ_s as μ → ∞, non-rotating", cell)

    # The paper's cell with non-rotating runs at mu = 1, 2, 8: its non-rotating rows have
    # numbers, its rotating ones say "not run".
    size = os.path.join(d, "size")
    os.makedirs(size)
    big = [dict(r, run=f"run_{k:04d}") for k, r in enumerate(
        r for r in rows if r["Material/Rotation"] == "false" and r["Material/Friction coefficient"] in (1, 2, 8)
        and r["status"] == "finished")]
    with open(os.path.join(size, "summary.csv"), "w", newline="") as f:
        w = csv.DictWriter(f, fieldnames=list(rows[0].keys()))
        w.writeheader()
        w.writerows(big)
    size_rows = paper_figures.read_study(size)
    res = paper_figures.comparison(study_rows, [], size_rows)
    check(all(x.tolerance.strip() for x in res), "every row has a tolerance text, with the paper's cell")
    m, e, _ = paper_figures.mean_over_seeds(size_rows, "mu_s", False, 8)
    x = row("μ_s as μ → ∞, non-rotating", "1600 disks")
    check(x.gouge == paper_figures.fmt(m, e) and x.ok == paper_figures.agrees(m, e, 1.43)[0],
          f"the paper's cell at μ → ∞, non-rotating: {x.gouge}")
    x = row("μ_s as μ → ∞, rotating", "1600 disks")
    check(x.gouge == "not run", f"the paper's cell has no rotating runs: {x.gouge}")
    x = row("upper end of the window (non-rotating μ_s = μ)", "1600 disks")
    check(x.gouge != "not run" and "2σ" in x.tolerance, f"the paper's cell's crossing, judged by the rule: {x.gouge}")
    x = row("μ_h < μ at large μ, non-rotating", "1600 disks")
    check(x.ok is True, f"the paper's cell, μ_h < μ at μ = 8: {x.gouge}")
    check(len([x for x in res if "1600 disks (the paper's cell) against 400 disks" in x.claim]) == 3,
          "the two cells side by side at each μ of the paper's cell")

finish()
