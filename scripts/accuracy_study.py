#!/usr/bin/python3
"""The speed-accuracy study of the DEM's knobs (docs/accuracy.md).

    /usr/bin/python3 scripts/accuracy_study.py [--gouge BIN] [--runs DIR] [--jobs N]
                                               [--only STUDY[,STUDY...]] [--list]

Each study is a set of `gouge dem` runs of the quick scene on a reduced cell, one
knob changed at a time. Every run keeps its own folder under DIR/STUDY/CASE (run.h5,
log.txt, cpu_seconds.txt), so the study resumes where it was interrupted: a run whose
run.h5 holds a final status and whose CPU time is recorded is not run again. The
tables docs/accuracy/STUDY.csv are written from whatever has finished (one row per
run); scripts/accuracy_tables.py turns them into the error models and plots.
"""
import argparse
import math
import os
import subprocess
import sys
from pathlib import Path

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "python"))
import gouge  # noqa: E402
from table_csv import write_csv  # noqa: E402

ROOT = Path(__file__).resolve().parent.parent
SCENE = ROOT / "examples" / "shear_cell_quick.prm"
# The reduced cell of every study: 400 disks in a cell of length 40 keep the quick
# scene's aspect ratio (gap about 45 at p0 = 1e-3); its cost is 1/8 of the quick cell's.
SMALL = ["Cell/Number of disks=400", "Cell/Cell length=40"]
COMMON = ["Output/Progress interval=0", "Output/VTK=false", "Output/Snapshots per unit strain=0.001"]
CONTACT_DURATION = math.pi * math.sqrt(0.5 * math.pi)  # π sqrt(m_eff / kn), R0 = ρ = kn = 1


def v0_cases():
    for mu in ("0.05", "0.5", "4"):
        for rotation in ("true", "false"):
            # Slower still only where the rate dependence is expected largest (sticking,
            # non-rotating disks at μ = 4) and for the quick scene's μ, one seed: they
            # cost 16 and 32 times the 5e-4 run.
            slow = ("6.25e-5", "3.125e-5") if (mu, rotation) in (("4", "false"), ("0.5", "true")) else ()
            for v0 in ("4e-3", "2e-3", "1e-3", "5e-4", "2.5e-4", "1.25e-4") + slow:
                for seed in ("1", "2") if v0 not in slow else ("1",):
                    yield (f"mu{mu}_rot{rotation[0]}_v{v0}_s{seed}",
                           {"mu": mu, "rotation": rotation, "v0": v0, "seed": seed},
                           SMALL + [f"Material/Friction coefficient={mu}", f"Material/Rotation={rotation}",
                                    f"Loading/Shear velocity={v0}", f"Cell/Seed={seed}"])


def time_step_cases():
    for fraction in ("3.3", "5", "7", "10", "20", "40", "80"):
        dt = CONTACT_DURATION / float(fraction)
        for seed in ("1", "2", "3", "4") if fraction in ("10", "20", "40", "80") else ("1", "2"):
            yield (f"dt{fraction}_s{seed}",
                   {"mu": "0.5", "rotation": "true", "contact_duration_over_dt": fraction, "dt": f"{dt:.6g}",
                    "seed": seed},
                   SMALL + [f"Integration/Time step={dt:.6g}", f"Cell/Seed={seed}"])
    # Sticking contacts of non-rotating disks at large μ carry the largest forces.
    for fraction in ("5", "10", "20", "40", "80"):
        dt = CONTACT_DURATION / float(fraction)
        for seed in ("1", "2"):
            yield (f"dt{fraction}_mu4_rotf_s{seed}",
                   {"mu": "4", "rotation": "false", "contact_duration_over_dt": fraction, "dt": f"{dt:.6g}",
                    "seed": seed},
                   SMALL + [f"Integration/Time step={dt:.6g}", f"Cell/Seed={seed}", "Material/Friction coefficient=4",
                            "Material/Rotation=false"])
    yield from time_step_extreme_cases()


def time_step_extreme_cases():
    # Rotating disks at both ends of mu (the paper study's extremes): at t_n/10 the audit
    # missed its bound there (docs/reproduction.md).
    for mu in ("0.0001", "8"):
        for fraction in ("10", "20", "40", "80"):
            dt = CONTACT_DURATION / float(fraction)
            for seed in ("1", "2"):
                yield (f"dt{fraction}_mu{mu}_rott_s{seed}",
                       {"mu": mu, "rotation": "true", "contact_duration_over_dt": fraction, "dt": f"{dt:.6g}",
                        "seed": seed},
                       SMALL + [f"Integration/Time step={dt:.6g}", f"Cell/Seed={seed}",
                                f"Material/Friction coefficient={mu}"])


def cell_size_cases():
    for disks, seeds in ((400, ("1", "2", "3")), (800, ("1", "2")), (1600, ("1",)), (3200, ("1",)), (6400, ("1",))):
        length = 40 * math.sqrt(disks / 400)
        for seed in seeds:
            yield (f"n{disks}_s{seed}", {"disks": str(disks), "length": f"{length:.6g}", "seed": seed},
                   [f"Cell/Number of disks={disks}", f"Cell/Cell length={length:.6g}", f"Cell/Seed={seed}"])


def strain_length_cases():
    for seed in ("1", "2"):
        yield (f"long_s{seed}", {"shear_strain": "10", "seed": seed},
               SMALL + ["Protocol/Shear strain=10", f"Cell/Seed={seed}"])


def preparation_cases():
    for viscosity, energy in (("0.01", "1e-10"), ("0.001", "1e-10"), ("0.01", "1e-12")):
        for seed in ("1", "2"):
            yield (f"eta{viscosity}_ke{energy}_s{seed}",
                   {"preparation_viscosity": viscosity, "relaxation_kinetic_energy": energy, "seed": seed},
                   SMALL + [f"Protocol/Preparation viscosity={viscosity}",
                            f"Protocol/Relaxation kinetic energy={energy}", f"Cell/Seed={seed}"])


def output_cost_cases():
    # What a run pays for observables and files it may not need (docs/accuracy.md,
    # "What a scene pays for"); the trajectories do not depend on any of them.
    settings = (("baseline", []), ("no_kinematics", ["Output/Contact kinematics=false"]),
                ("snapshots_50", ["Output/Snapshots per unit strain=50"]),
                ("snapshots_50_vtk", ["Output/Snapshots per unit strain=50", "Output/VTK=true"]),
                ("samples_100", ["Output/Samples per unit strain=100"]))
    for name, extra in settings:
        for seed in ("1", "2"):
            yield (f"{name}_s{seed}", {"output": name, "seed": seed}, SMALL + [f"Cell/Seed={seed}"] + extra)


def mode_floor_cases():
    # The contact-motion modes' floor that does not scale with v0: if it is the
    # undamped vibration of the network, a heavier body viscosity in the shear stage
    # lowers it and leaves the shear-driven part (docs/accuracy.md, "Mode means").
    for viscosity in ("1e-2",):
        for v0 in ("5e-4", "1.25e-4"):
            yield (f"eta{viscosity}_v{v0}_s1", {"body_viscosity": viscosity, "v0": v0, "seed": "1"},
                   SMALL + [f"Material/Body viscosity={viscosity}", f"Loading/Shear velocity={v0}", "Cell/Seed=1"])


PAPER_CELL = ["Cell/Number of disks=1600", "Cell/Cell length=80", "Protocol/Shear strain=3",
              "Stability/Maximum overlap fraction=0.5"]
# The top plate's disks weigh about 130 on this cell (0 below: Gouge's default, their mass).
PLATE_MASSES = ("0", "13", "1300")


def limits_cases():
    """The large-mu limits on the paper's cell (1600 disks, L = 80), one factor of the
    uncertainty budget at a time around the study's point (t_n/20, v0 = 2.5e-4, the plate
    disks' mass, 1600 disks), three seeds each. Listed by priority: the time step, the
    rate, the plate's mass, the size, then mu = 4 where mu = 8 moved."""
    def case(group, mu, rotation, seed, fraction="20", v0=2.5e-4, mass="0", disks=1600):
        dt = CONTACT_DURATION / float(fraction)
        name = f"{group}_mu{mu}_rot{rotation[0]}_dt{fraction}_v{v0:g}_m{mass}_n{disks}_s{seed}"
        cell = PAPER_CELL if disks == 1600 else [f"Cell/Number of disks={disks}", "Cell/Cell length=80"] + PAPER_CELL[2:]
        return (name, {"group": group, "mu": mu, "rotation": rotation, "contact_duration_over_dt": fraction,
                       "dt": f"{dt:.6g}", "v0": f"{v0:g}", "plate_mass": mass, "seed": seed},
                cell + [f"Integration/Time step={dt:.6g}", f"Cell/Seed={seed}", f"Material/Friction coefficient={mu}",
                        f"Material/Rotation={rotation}", f"Loading/Shear velocity={v0:g}", f"Loading/Plate mass={mass}"])
    seeds = ("1", "2", "3")
    rotations = ("false", "true")
    for fraction in ("20", "40", "79"):
        for rotation in rotations:
            for seed in seeds:
                yield case("dt", "8", rotation, seed, fraction=fraction)
    for v0 in (1.25e-4, 6.25e-5):
        for rotation in rotations:
            for seed in seeds:
                yield case("v0", "8", rotation, seed, v0=v0)
    for mass in PLATE_MASSES[1:]:
        for rotation in rotations:
            for seed in seeds:
                yield case("mass", "8", rotation, seed, mass=mass)
    # v0 follows the gap (about 46, 92, 184 on this L), so that I is the study's.
    for disks, v0 in ((800, 1.25e-4), (3200, 5e-4)):
        for rotation in rotations:
            for seed in seeds:
                yield case("size", "8", rotation, seed, v0=v0, disks=disks)
    for fraction in ("20", "79"):
        for seed in seeds:
            yield case("dt", "4", "false", seed, fraction=fraction)


def budget_cases():
    """The dissipation budget on the paper's cell, mu = 0.5 to 8, both rotations, one seed:
    which accounting of the frictional power gives the paper's mu_h (scripts/budget_table.py,
    docs/reproduction.md). v0 is the paper study's, doubled with the gap (I the study's);
    each run once more with the experimental rebuild that drops the tangential history."""
    v0_of = {"0.5": "1e-3", "0.6": "1e-3", "0.7": "1e-3", "0.9": "1e-3", "1": "1e-3", "2": "5e-4", "4": "2.5e-4",
             "8": "2.5e-4"}
    dt = CONTACT_DURATION / 20
    for drop in ("false", "true"):
        for rotation in ("true", "false"):
            for mu, v0 in v0_of.items():
                yield (f"mu{mu}_rot{rotation[0]}{'_drop' if drop == 'true' else ''}",
                       {"mu": mu, "rotation": rotation, "v0": v0, "drop_history": drop, "seed": "1"},
                       PAPER_CELL[:2] + ["Protocol/Shear strain=2", "Stability/Maximum overlap fraction=0.5",
                                         f"Integration/Time step={dt:.6g}", f"Material/Friction coefficient={mu}",
                                         f"Material/Rotation={rotation}", f"Loading/Shear velocity={v0}",
                                         "Output/Dissipation budget=true",
                                         f"Integration/Drop history on rebuild={drop}", "Cell/Seed=1"])


STUDIES = {"v0": v0_cases, "time_step": time_step_cases, "cell_size": cell_size_cases,
           "strain_length": strain_length_cases, "preparation": preparation_cases, "output_cost": output_cost_cases,
           "mode_floor": mode_floor_cases, "limits": limits_cases,
           "budget": budget_cases}
FINAL = ("finished", "unreliable", "unstable")
SUMMARY = ("mu_s", "mu_s_err", "mu_h", "mu_h_err", "energy_residual", "critical_state_start_strain",
           "mean_abs_rolling", "mean_abs_dislocation", "mean_abs_sliding", "mean_abs_rigid_body")


def read_run(folder):
    """The folder's run.h5, or None while there is none to read (not started, or cut off)."""
    try:
        return gouge.read_run(folder / "run.h5")
    except gouge.FormatError:
        return None


def status_of(folder, run=None):
    run = read_run(folder) if run is None else run
    if run is None or "status" not in run["summary"].attrs:
        return "not started"
    return run.status


def done(folder, run=None):
    return status_of(folder, run).startswith(FINAL) and (folder / "cpu_seconds.txt").exists()


def row_of(study, name, knobs, folder):
    run = read_run(folder)  # once: status, summary and series of the row
    row = {"study": study, "case": name, **knobs, "status": status_of(folder, run)}
    if not done(folder, run):  # a run that has just ended has no CPU time yet
        return None
    s = run["summary"].attrs
    for key in SUMMARY:
        row[key] = float(s[key]) if key in s else math.nan
    row["steps"] = int(s["steps"])
    row["disks"] = int(s["disks"])
    top, bottom = (run.series(k, gouge.Stage.SHEAR) for k in ("plate_top_y", "plate_bottom_y"))
    gap = float((top - bottom).mean()) if len(top) else math.nan
    prm = gouge.text(run.attrs["parameters"])
    v0 = p0 = None
    for line in prm.splitlines():
        words = line.split("#")[0].split("=")
        if len(words) == 2 and "Shear velocity" in words[0]:
            v0 = float(words[1])
        if len(words) == 2 and words[0].strip() == "set Pressure":
            p0 = float(words[1])
    row["gap"] = gap
    # I = γ̇ d sqrt(ρ / p0) with γ̇ = 2 v0 / gap, d = 2 R0 = 2, ρ = 1 (the quick scene's units).
    row["inertial_number"] = 2 * v0 / gap * 2 * math.sqrt(1 / p0) if v0 and p0 and gap == gap else math.nan
    row["cpu_seconds"] = float((folder / "cpu_seconds.txt").read_text().split()[0])
    return row


def write_table(study, cases, runs):
    rows = [r for r in (row_of(study, n, k, runs / study / n) for n, k, _ in cases) if r]
    if not rows:
        return 0
    write_csv(ROOT / "docs" / "accuracy" / f"{study}.csv", rows,
              f"/usr/bin/python3 scripts/accuracy_study.py --only {study}")
    return len(rows)


def main():
    a = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    a.add_argument("--gouge", default=str(ROOT / "build" / "apps" / "gouge"))
    a.add_argument("--runs", default=str(ROOT / "runs" / "accuracy"))
    a.add_argument("--jobs", type=int, default=os.cpu_count() or 1)
    a.add_argument("--only", default=",".join(STUDIES))
    a.add_argument("--list", action="store_true", help="print the cases and their state, run nothing")
    o = a.parse_args()
    runs = Path(o.runs)
    chosen = o.only.split(",")
    for s in chosen:
        if s not in STUDIES:
            sys.exit(f"accuracy_study: --only: unknown study '{s}' (allowed: {', '.join(STUDIES)})")
    todo = []
    for s in chosen:
        for name, knobs, overrides in STUDIES[s]():
            folder = runs / s / name
            if o.list:
                print(f"{s:14s} {name:28s} {status_of(folder)}")
            elif not done(folder):
                if status_of(folder).startswith(FINAL):
                    # Ended while no study watched it: its CPU time is unknown, so it runs again.
                    for f in folder.iterdir():
                        f.unlink() if f.is_file() else None
                todo.append((s, name, folder, overrides))
    if o.list:
        return
    print(f"accuracy_study: {len(todo)} runs to do on {o.jobs} jobs", flush=True)
    running = {}
    while todo or running:
        while todo and len(running) < o.jobs:
            s, name, folder, overrides = todo.pop(0)
            folder.mkdir(parents=True, exist_ok=True)
            args = [o.gouge, "dem", str(SCENE), "--output", str(folder)]
            if (folder / "checkpoint.h5").exists():
                args.append("--resume")
            for x in COMMON + overrides:
                args += ["--set", x]
            log = open(folder / "log.txt", "a")
            p = subprocess.Popen(args, stdout=log, stderr=subprocess.STDOUT)
            running[p.pid] = (s, name, folder, log)
        pid, status, usage = os.wait4(-1, 0)
        if pid not in running:
            continue
        s, name, folder, log = running.pop(pid)
        log.close()
        code = os.waitstatus_to_exitcode(status)
        cpu = usage.ru_utime + usage.ru_stime
        # A resumed run adds its CPU time to what the interrupted part used.
        partial = folder / "cpu_partial.txt"
        total = cpu + (float(partial.read_text()) if partial.exists() else 0.0)
        if status_of(folder).startswith(FINAL):
            (folder / "cpu_seconds.txt").write_text(f"{total:.3f} exit {code}\n")
        else:
            partial.write_text(f"{total:.3f}")
        print(f"accuracy_study: {s}/{name}: {status_of(folder)} (exit {code}, {cpu:.0f} s CPU)", flush=True)
        write_table(s, list(STUDIES[s]()), runs)
    for s in chosen:
        n = write_table(s, list(STUDIES[s]()), runs)
        print(f"accuracy_study: docs/accuracy/{s}.csv: {n} runs", flush=True)


if __name__ == "__main__":
    main()
