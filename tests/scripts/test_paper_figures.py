#!/usr/bin/python3
"""The paper's figure scripts on synthetic runs with known values: the quake catalogue
finds the drops it was given, the plotted means are the stored ones, and the comparison
finds the crossings of mu_s = mu that were built in.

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
    res = paper_figures.comparison(study_rows, [])
    window = next(x for x in res if x[0].startswith("window"))
    # Non-rotating 0.1 + 1.4 mu / (mu + 0.3) = mu above 1 at mu^2 - 1.2 mu - 0.03 = 0.
    upper = max(np.roots([1, 0.3 - 0.1 - 1.4, -0.03]).real)
    c_non = paper_figures.crossings(study_rows, False)
    check(len(c_non) == 1 and abs(math.log(c_non[0] / upper)) < 0.25,
          f"non-rotating crossing at {c_non} (exact {upper:.3f})")
    check(f"{c[0]:.2g} < μ < {c_non[0]:.2g}" == window[2], f"the window's ends are the two crossings: {window[2]}")
    text = paper_figures.markdown(res, study_rows, (10, 2))
    check("1 stopped" in text and "| what the paper states |" in text, "the table names the stopped run")

finish()
