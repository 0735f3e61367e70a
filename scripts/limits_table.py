#!/usr/bin/python3
"""The large-mu limits on the paper's cell and their uncertainty budget (docs/reproduction.md,
"The limits, converged"), from docs/accuracy/limits.csv (scripts/accuracy_study.py --only limits).

    /usr/bin/python3 scripts/limits_table.py [--table CSV] [--output CSV]

Each factor is varied alone around the study's point on the paper's cell (1600 disks,
L = 80, t_n/20, v0 = 2.5e-4, the plate disks' own mass, strain 3), three seeds each. Per
setting: the mean mu_s over the seeds and its error, the larger of the seeds' standard
error and the runs' block-average errors over sqrt(seeds) (the block error of one run is
the larger, about twice the seeds' spread at mu = 8 non-rotating: it is conservative).
A factor's effect is its setting's mean against the study point's, relative, with the two
errors in quadrature. Printed as markdown; the CSV has one row per setting.
"""
import argparse
import csv
import math
import sys
from collections import defaultdict
from pathlib import Path

from table_csv import write_csv  # the scripts' folder is the first on sys.path

ROOT = Path(__file__).resolve().parent.parent
BASE = {"contact_duration_over_dt": "20", "v0": "0.00025", "plate_mass": "0", "disks": "1600"}
FACTORS = (("dt", "contact_duration_over_dt", "time step t_n/"), ("v0", "v0", "v0 = "),
           ("mass", "plate_mass", "plate mass "), ("size", "disks", "disks: "))


def read(path):
    with open(path) as f:
        return list(csv.DictReader(line for line in f if not line.startswith("#")))


def setting_of(r):
    return tuple(r[k] for k in BASE)


def summarise(runs):
    ok = [r for r in runs if r["status"] == "finished"]
    if not ok:
        return None
    m = [float(r["mu_s"]) for r in ok]
    mean = sum(m) / len(m)
    seed_se = math.sqrt(sum((x - mean) ** 2 for x in m) / (len(m) - 1) / len(m)) if len(m) > 1 else math.inf
    block_se = math.sqrt(sum(float(r["mu_s_err"]) ** 2 for r in ok)) / len(ok)
    return {"mean": mean, "err": max(seed_se, block_se), "seed_se": seed_se, "block_se": block_se, "seeds": len(ok),
            "stopped": len(runs) - len(ok), "cpu": sum(float(r["cpu_seconds"]) for r in runs),
            "residual": sum(float(r["energy_residual"]) for r in ok) / len(ok)}


def main():
    a = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    a.add_argument("--table", default=str(ROOT / "docs" / "accuracy" / "limits.csv"))
    a.add_argument("--output", default=str(ROOT / "docs" / "reproduction" / "limits.csv"))
    o = a.parse_args()
    if not Path(o.table).exists():
        sys.exit(f"limits_table: {o.table} does not exist: run scripts/accuracy_study.py --only limits first")
    groups = defaultdict(list)
    for r in read(o.table):
        groups[(r["mu"], r["rotation"], setting_of(r))].append(r)
    base_setting = tuple(BASE.values())
    rows, cpu = [], 0.0
    def order(kv):
        (mu, rotation, setting) = kv[0]
        moved = [i for i, key in enumerate(BASE) if setting[i] != BASE[key]]
        # Toward the limit: finer steps, slower drives, heavier plates, larger cells.
        return (-float(mu), rotation, moved[0] if moved else -1,
                [-float(v) if key == "v0" else float(v) for key, v in zip(BASE, setting)])

    for (mu, rotation, setting), runs in sorted(groups.items(), key=order):
        s = summarise(runs)
        cpu += sum(float(r["cpu_seconds"]) for r in runs)
        if s is None:
            continue
        base = summarise(groups.get((mu, rotation, base_setting), []))
        changed = [(label, setting[list(BASE).index(key)]) for _, key, label in FACTORS
                   if setting[list(BASE).index(key)] != BASE[key]]
        name = ", ".join(f"{label}{value}" for label, value in changed) or "the study's point"
        effect = effect_err = math.nan
        if base and changed:
            effect = s["mean"] / base["mean"] - 1
            effect_err = math.hypot(s["err"] / base["mean"], s["mean"] * base["err"] / base["mean"] ** 2)
        rows.append({"mu": mu, "rotation": rotation, "setting": name, "seeds": s["seeds"], "stopped": s["stopped"],
                     "mu_s": s["mean"], "mu_s_err": s["err"], "seed_se": s["seed_se"], "block_se": s["block_se"],
                     "effect": effect, "effect_err": effect_err, "energy_residual": s["residual"],
                     "cpu_seconds": s["cpu"]})
    out = Path(o.output)
    if not rows:
        sys.exit(f"limits_table: no finished setting in {o.table}")
    write_csv(out, rows, "/usr/bin/python3 scripts/limits_table.py", digits=5)
    print("| μ | rotating | setting | seeds | μ_s | effect on μ_s | audit residual | CPU s |")
    print("|---|---|---|---|---|---|---|---|")
    for r in rows:
        eff = "" if math.isnan(r["effect"]) else f"{100 * r['effect']:+.1f} ± {100 * r['effect_err']:.1f} %"
        stopped = f" ({r['stopped']} stopped)" if r["stopped"] else ""
        print(f"| {r['mu']} | {r['rotation']} | {r['setting']} | {r['seeds']}{stopped} | "
              f"{r['mu_s']:.4f} ± {r['mu_s_err']:.4f} | {eff} | {r['energy_residual']:.1e} | {r['cpu_seconds']:.0f} |")
    print(f"limits_table: {out}; the runs took {cpu:.0f} s of CPU ({cpu / 3600:.1f} h)")


if __name__ == "__main__":
    main()
