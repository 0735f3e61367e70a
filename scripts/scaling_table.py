#!/usr/bin/python3
"""The table of scripts/scaling_study.sh: DIR/scaling.csv and DIR/scaling.md.

usage: scripts/scaling_table.py DIR

One row per stage of each tiled cell: the export (Gouge's preparation, tiling and
settling), LAMMPS on each rank count, Gouge's engine (gouge_bench_dem --tile), the
import and cg; with the wall seconds, the ns per particle-step of the timed loop (LAMMPS's
'Loop time', the benchmark's median), the peak resident memory (MiB, per process) and
LAMMPS's own estimate per rank. Then the projection of a strain-2 run of each cell at
the quick scene's rate, from the measured throughputs.
"""
import csv
import glob
import os
import re
import sys

FIELDS = ["stage", "tile", "engine", "ranks", "atoms", "wall_s", "ns_per_particle_step", "peak_rss_mib",
          "lammps_mib_per_rank"]


def lammps_loop(log):
    text = open(log).read()
    m = re.search(r"Loop time of (\S+) on (\d+) procs for (\d+) steps with (\d+) atoms", text)
    mem = re.search(r"Per MPI rank memory allocation \(min/avg/max\) = \S+ \| (\S+) \|", text)
    if not m:
        raise SystemExit(f"scaling_table.py: {log} has no 'Loop time' line: LAMMPS did not finish")
    seconds, steps, atoms = float(m[1]), int(m[3]), int(m[4])
    return atoms, 1e9 * seconds / (steps * atoms), float(mem[1]) if mem else ""


def bench_figures(log):
    f = {}
    for line in open(log):
        words = line.split()
        if len(words) == 2:
            f[words[0]] = words[1]
    return f


def export_entry(path, key):
    for line in open(path):
        k, _, v = line.partition(" = ")
        if k == key:
            return v.strip()
    return ""


def main():
    out = sys.argv[1]
    rows = []
    for path in sorted(glob.glob(os.path.join(out, "rows", "*.csv"))):
        name, tile, engine, ranks, wall, ns, rss = next(csv.reader(open(path)))
        r = dict(stage=name, tile=int(tile), engine=engine, ranks=int(ranks), atoms="", wall_s=float(wall),
                 ns_per_particle_step=ns, peak_rss_mib=float(rss), lammps_mib_per_rank="")
        meta = os.path.join(out, f"tile{tile}", "deck", "gouge_export.txt")
        r["atoms"] = sum(int(export_entry(meta, k)) for k in ("free_count", "bottom_count", "top_count"))
        if engine == "lammps":
            atoms, r["ns_per_particle_step"], r["lammps_mib_per_rank"] = lammps_loop(
                os.path.join(out, f"tile{tile}", f"lammps_np{ranks}", "log.lammps"))
            assert atoms == r["atoms"]
        elif engine == "gouge":
            f = bench_figures(os.path.join(out, "rows", f"{name}.log"))
            r["ns_per_particle_step"] = float(f["ns_per_particle_step"])
            r["atoms"] = int(float(f["particles"]))
        rows.append(r)
    order = {"export": 0, "gouge": 1, "lammps": 2, "import": 3, "cg": 4}
    rows.sort(key=lambda r: (r["tile"], order[r["engine"]], r["ranks"]))
    with open(os.path.join(out, "scaling.csv"), "w", newline="") as f:
        w = csv.DictWriter(f, fieldnames=FIELDS)
        w.writeheader()
        w.writerows(rows)

    lines = ["| cell (tile) | stage | ranks | wall s | ns per particle-step | peak memory MiB per process |",
             "|---|---|---|---|---|---|"]
    for r in rows:
        ns = r["ns_per_particle_step"]
        lines.append(f"| {r['atoms']} disks ({r['tile']}×{r['tile']}) | {r['engine']} | {r['ranks']} "
                     f"| {r['wall_s']:.1f} | {float(ns):.0f} | {r['peak_rss_mib']:.0f} |" if ns != "" else
                     f"| {r['atoms']} disks ({r['tile']}×{r['tile']}) | {r['engine']} | {r['ranks']} "
                     f"| {r['wall_s']:.1f} | – | {r['peak_rss_mib']:.0f} |")
    # A strain-2 run of each cell at the quick scene's rate: 2 gap / (2 v0 dt) steps.
    lines += ["", "| cell | steps for strain 2 | engine, ranks | projected wall time (1 core per rank) |",
              "|---|---|---|---|"]
    for tile in sorted({r["tile"] for r in rows}):
        meta = os.path.join(out, f"tile{tile}", "deck", "gouge_export.txt")
        gap, v0, dt = (float(export_entry(meta, k)) for k in ("initial_gap", "shear_velocity", "time_step"))
        steps = 2 * gap / (2 * v0 * dt)
        for r in rows:
            if r["tile"] == tile and r["engine"] in ("gouge", "lammps"):
                hours = steps * r["atoms"] * float(r["ns_per_particle_step"]) * 1e-9 / 3600
                lines.append(f"| {r['atoms']} disks | {steps:.3g} | {r['engine']}, {r['ranks']} | {hours:.3g} h |")
    open(os.path.join(out, "scaling.md"), "w").write("\n".join(lines) + "\n")
    print("\n".join(lines))


if __name__ == "__main__":
    main()
