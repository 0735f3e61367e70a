#!/usr/bin/python3
"""Which accounting of the frictional power gives the paper's mu_h (docs/reproduction.md,
"Which accounting gives the paper's mu_h"): the dissipation budget's runs of
`scripts/accuracy_study.py --only budget`, each mu_h estimator over the critical state.

    /usr/bin/python3 scripts/budget_table.py [--runs DIR] [--output CSV] [--window STRAIN]

Per run (mu, rotation), all over the critical-state samples (/summary@critical_state_start_strain)
and normalised by P0 = <F_n> 2 v0 as the C++ critical state does:
  mu_h          the engine's, per step (the series' power; /summary@mu_h)
  mu_h_free     friction between free disks alone (the plate disks' contacts left out)
  mu_h_kept     without the spring energy released when contacts open
  mu_h_sampled  the paper's Eq. "power" with dDx_t/dt differenced over the sample interval
  mu_h_window_sd, _min, _max  the spread of mu_h over windows of --window of strain
  mu_h_drop     the engine's mu_h of the same run with Integration/Drop history on rebuild
  viscous_over_friction  the viscous work over the frictional work (the paper: < 1e-3)
Errors are block-average standard errors (python/gouge/stats.py).
"""
import argparse
import math
import os
import sys
from pathlib import Path

import numpy as np

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "python"))
import gouge  # noqa: E402
from gouge.stats import block_average  # noqa: E402
from table_csv import write_csv  # noqa: E402

ROOT = Path(__file__).resolve().parent.parent
MU = ("0.5", "0.6", "0.7", "0.9", "1", "2", "4", "8")
# The paper's mu_h read from its Fig. "mu_mu" (b) and its concluding remark; None where it
# states nothing at that mu. Rotating: 0.28 at 0.6 falling to 0.22 at 0.9, the peak at 0.5.
PAPER = {("0.6", "true"): 0.28, ("0.9", "true"): 0.22}
VISCOUS = ("normal", "tangential", "coupling", "body_translation", "body_spin")


def rates(run, column, rows):
    """The column's mean rate over each sample interval of the critical state (a
    cumulative column differenced, as the power column is made)."""
    t = run.series("time")
    x = run.series(column)
    return (x[rows] - x[rows - 1]) / (t[rows] - t[rows - 1])


def estimates(folder, window):
    run = gouge.read_run(folder / "run.h5")
    s = run["summary"].attrs
    strain = run.series("shear_strain")
    start = float(s["critical_state_start_strain"])
    rows = np.nonzero(strain >= start)[0]
    rows = rows[rows > 0]
    if len(rows) < 2:
        raise SystemExit(f"budget_table: {folder}/run.h5 has {len(rows)} samples of the critical state "
                         f"(from strain {start:.3g}); it needs 2 or more")
    fn = run.series("force_normal")[rows].mean()
    v0 = float(run["timeseries"].attrs["shear_velocity"])
    p0 = fn * 2 * v0
    out = {"mu_s": float(s["mu_s"]), "mu_s_err": float(s["mu_s_err"])}

    def put(name, q):
        m, e, _ = block_average(q / p0)
        out[name], out[name + "_err"] = m, e

    put("mu_h", run.series("power")[rows])
    put("mu_h_free", rates(run, "budget_friction_free_free", rows))
    put("mu_h_kept", rates(run, "heat", rows) - rates(run, "budget_released_on_opening", rows))
    put("mu_h_sampled", run.series("budget_sampled_power")[rows])
    # Short windows: mu_h of each run of `window` strain, as a short study would see it.
    q = run.series("power")[rows] / p0
    edges = np.arange(strain[rows[0]], strain[rows[-1]], window)
    per_window = [q[(strain[rows] >= a) & (strain[rows] < a + window)].mean() for a in edges[:-1]]
    out["windows"] = len(per_window)
    out["mu_h_window_sd"] = float(np.std(per_window, ddof=1)) if len(per_window) > 1 else math.nan
    out["mu_h_window_min"] = float(np.min(per_window)) if per_window else math.nan
    out["mu_h_window_max"] = float(np.max(per_window)) if per_window else math.nan
    heat = run.series("heat")
    viscous = sum(run.series(f"budget_viscous_{k}") for k in VISCOUS)
    out["viscous_over_friction"] = float((viscous[rows[-1]] - viscous[rows[0] - 1]) / (heat[rows[-1]] - heat[rows[0] - 1]))
    for k in VISCOUS:
        v = run.series(f"budget_viscous_{k}")
        out[f"viscous_{k}_over_friction"] = float((v[rows[-1]] - v[rows[0] - 1]) / (heat[rows[-1]] - heat[rows[0] - 1]))
    return out


def main():
    a = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    a.add_argument("--runs", default=str(ROOT / "runs" / "accuracy"), help="the study's --runs (its budget/ inside)")
    a.add_argument("--output", default=str(ROOT / "docs" / "reproduction" / "budget.csv"))
    a.add_argument("--window", type=float, default=0.1, help="strain of the short windows (default 0.1)")
    o = a.parse_args()
    if not o.window > 0:
        sys.exit(f"budget_table: --window = {o.window}: must be > 0")
    rows = []
    for rotation in ("true", "false"):
        for mu in MU:
            folder = Path(o.runs) / "budget" / f"mu{mu}_rot{rotation[0]}"
            if not (folder / "cpu_seconds.txt").exists():
                continue
            r = {"mu": mu, "rotation": rotation, **estimates(folder, o.window)}
            drop = folder.parent / (folder.name + "_drop")
            if (drop / "cpu_seconds.txt").exists():
                d = estimates(drop, o.window)
                r["mu_h_drop"], r["mu_h_drop_err"] = d["mu_h"], d["mu_h_err"]
                r["mu_s_drop"], r["mu_s_drop_err"] = d["mu_s"], d["mu_s_err"]
            r["paper_mu_h"] = PAPER.get((mu, rotation), "")
            rows.append(r)
    if not rows:
        sys.exit(f"budget_table: no finished run under {o.runs}/budget")
    out = Path(o.output)
    write_csv(out, rows, f"/usr/bin/python3 scripts/budget_table.py --window {o.window:g}", digits=5)
    cols = ("mu_s", "mu_h", "mu_h_free", "mu_h_kept", "mu_h_sampled", "mu_h_drop")
    print("| mu | rotating | " + " | ".join(cols) + " | window sd | viscous/friction |")
    print("|---" * (len(cols) + 4) + "|")
    for r in rows:
        cells = [f"{r[c]:.3f} ± {r[c + '_err']:.3f}" if c in r else "" for c in cols]
        print(f"| {r['mu']} | {r['rotation']} | " + " | ".join(cells) +
              f" | {r['mu_h_window_sd']:.3f} | {r['viscous_over_friction']:.2e} |")
    print(f"budget_table: {out} ({len(rows)} runs)")


if __name__ == "__main__":
    main()
