#!/usr/bin/python3
"""The DEM's stability matrix: `gouge dem` at the edges of its parameter space.

    /usr/bin/python3 scripts/stability_matrix.py --gouge build-dem/apps/gouge --runs runs/stability [--quick]
        [--only NAME]... [--csv docs/stability/dem_matrix.csv]

Each case is the quick scene (examples/shear_cell_quick.prm) on a 400-disk cell of length 40
with one or a few entries changed, run under `timeout`, one at a time. Its outcome is one of

    finished      exit 0, status 'finished', |energy_residual| < 0.01, figures sane
    unreliable    exit 3, status 'unreliable: ...' (the energy audit did not close)
    unstable      exit 3, status 'unstable: ...', checkpoint kept
    refused       exit 2, a message naming the parameter
    stopped       exit 0 after --stop-after-steps (the 10^6-disk case)
    hang          killed by the timeout
    nan           a NaN or Inf in a dataset or attribute of run.h5 or checkpoint.h5 (one in
                  checkpoint_unstable.h5, the state at a failure, makes the verdict BUG too)
    crash         any other exit code (1: a bug, or a signal)

and its verdict is 'ok' when the outcome is one the case allows (a time step at or above
the stability limit must be refused, for instance) and the output is clean, 'BUG'
otherwise. Resumable: a case whose outcome.json exists under --runs is not run again.
The CSV is rewritten from every recorded outcome at the end.
"""
import argparse
import csv
import json
import math
import os
import re
import shutil
import signal
import subprocess
import sys
import time

import numpy as np

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "python"))
import h5_finite  # noqa: E402
# By name: `gouge` here is the binary's path (run_case, main).
from gouge import read_run  # noqa: E402

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
SCENE = os.path.join(ROOT, "examples", "shear_cell_quick.prm")

SMALL = {
    "Cell/Number of disks": "400",
    "Cell/Cell length": "40",
    "Output/Progress interval": "0",
    "Output/Snapshots per unit strain": "0.001",
}

# Velocity Verlet's limit for a contact of two of the smallest disks (dem/scene.cpp):
# dt < 2 / sqrt(kn / (m_min / 2)), m_min = rho pi r_min^2. Defaults: r_min = 0.5, kn = rho = 1.
DT_LIMIT = 2.0 / math.sqrt(1.0 / (0.5 * math.pi * 0.25))
GAP = 45.0  # H of the relaxed 400-disk cell
V0_I01 = 0.1 * GAP / (2 * 2 * math.sqrt(1 / 1e-3))  # I = (2 v0 / H) d sqrt(rho / p0) = 0.1

FINISHED, UNRELIABLE, UNSTABLE, REFUSED, STOPPED = "finished", "unreliable", "unstable", "refused", "stopped"
RUNS = {FINISHED, UNRELIABLE, UNSTABLE}  # a run that may legitimately end any of these ways


NONROTATING_1600 = {"Cell/Number of disks": "1600", "Cell/Cell length": "80", "Material/Rotation": "false",
                    "Material/Friction coefficient": "8"}


def case(name, settings, allowed=RUNS, strain=None, quick_strain=None, args=(), timeout=900, refuses=None,
         full_only=False):
    """settings: entry -> value; allowed: outcomes that are correct; refuses: the parameter
    a refusal must name; strain / quick_strain: the shear strain (default 1.0, with --quick 0.2)."""
    return dict(name=name, settings=settings, allowed=set(allowed), strain=strain, quick_strain=quick_strain,
                args=list(args), timeout=timeout, refuses=refuses, full_only=full_only)


def cases():
    dt = lambda f: "%.6g" % (f * DT_LIMIT)
    return [
        case("baseline", {}, allowed={FINISHED}),
        case("mu_0", {"Material/Friction coefficient": "0"}),
        case("mu_1e-4", {"Material/Friction coefficient": "1e-4"}),
        case("mu_8", {"Material/Friction coefficient": "8"}),
        case("mu_100", {"Material/Friction coefficient": "100"}),
        case("kt_kn_0.01", {"Material/Tangential stiffness": "0.01"}),
        case("kt_kn_1", {"Material/Tangential stiffness": "1"}),
        case("no_damping", {"Material/Normal damping": "0", "Material/Tangential damping": "0",
                            "Material/Body viscosity": "0"}),
        case("no_damping_at_all", {"Material/Normal damping": "0", "Material/Tangential damping": "0",
                                   "Material/Body viscosity": "0", "Protocol/Preparation viscosity": "0",
                                   "Protocol/Relaxation maximum time": "2000"}),
        case("heavy_contact_damping", {"Material/Normal damping": "100", "Material/Tangential damping": "100"},
             allowed={REFUSED}, refuses="Normal damping"),
        case("extreme_contact_damping", {"Material/Normal damping": "1e5", "Material/Tangential damping": "1e5"},
             allowed={REFUSED}, refuses="Normal damping"),
        case("heavy_body_viscosity", {"Material/Body viscosity": "1"}),
        case("extreme_body_viscosity", {"Material/Body viscosity": "100"}, allowed={REFUSED}, refuses="Body viscosity"),
        case("extreme_preparation_viscosity", {"Protocol/Preparation viscosity": "100"}, allowed={REFUSED},
             refuses="Preparation viscosity"),
        case("dt_0.5_limit", {"Integration/Time step": dt(0.5)}),
        case("dt_0.75_limit", {"Integration/Time step": dt(0.75)}),
        case("dt_0.99_limit", {"Integration/Time step": dt(0.99)}),
        case("dt_1.0_limit", {"Integration/Time step": "%.17g" % DT_LIMIT}, allowed={REFUSED}, refuses="Time step"),
        case("dt_2.0_limit", {"Integration/Time step": dt(2.0)}, allowed={REFUSED}, refuses="Time step"),
        case("p0_1e-6", {"Loading/Pressure": "1e-6"}),
        case("p0_0.05", {"Loading/Pressure": "0.05"}),
        case("solid_fraction_0.01", {"Cell/Initial solid fraction": "0.01"}),
        case("solid_fraction_0.6", {"Cell/Initial solid fraction": "0.6"}),
        case("no_compression", {"Protocol/Compression time": "0", "Protocol/Relaxation maximum time": "2000"}),
        case("inertial_I_0.1", {"Loading/Shear velocity": "%.4g" % V0_I01}, strain=1.0, quick_strain=0.3),
        case("disks_3", {"Cell/Number of disks": "3"}),
        case("disks_16", {"Cell/Number of disks": "16"}),
        case("disks_1e6", {"Cell/Number of disks": "1000000"}, allowed={STOPPED, REFUSED},
             args=["--stop-after-steps", "10"], timeout=900),
        case("plate_mass_0", {"Loading/Plate mass": "0"}, allowed={FINISHED}),
        case("plate_mass_1e-6", {"Loading/Plate mass": "1e-6"}, allowed={REFUSED}, refuses="Plate mass"),
        case("plate_mass_1e4", {"Loading/Plate mass": "1e4"}),
        case("radius_ratio_1", {"Cell/Minimum radius factor": "1", "Cell/Maximum radius factor": "1"}),
        case("radius_ratio_5", {"Cell/Minimum radius factor": "0.333333", "Cell/Maximum radius factor": "1.666667"}),
        case("nonrotating_mu_8", {"Material/Rotation": "false", "Material/Friction coefficient": "8"}, strain=2.0,
             quick_strain=2.0, timeout=1500),
        # The same on the quick scene's own 1600-disk cell, where it stops at strain 1.6, and
        # the two knobs that might remove it (not with --quick: about 2 cpu minutes each).
        case("nonrotating_mu_8_1600", dict(NONROTATING_1600), strain=2.0, timeout=2400, full_only=True),
        case("nonrotating_mu_8_1600_dt_half", dict(NONROTATING_1600, **{"Integration/Time step": "0.025"}),
             strain=2.0, timeout=2400, full_only=True),
        case("nonrotating_mu_8_1600_kn_2", dict(NONROTATING_1600, **{"Material/Normal stiffness": "2",
                                                                     "Material/Tangential stiffness": "0.2"}),
             strain=2.0, timeout=2400, full_only=True),
        # Just beyond the limit of the explicit viscous torque (2 gamma dt = 3).
        case("preparation_viscosity_30", {"Protocol/Preparation viscosity": "30"}, allowed={REFUSED},
             refuses="Preparation viscosity"),
        case("disks_1", {"Cell/Number of disks": "1"}),
    ]


def non_finite(path):
    """Every dataset and attribute of an HDF5 file with a NaN or Inf: list of names."""
    nan, inf = h5_finite.non_finite(path)
    return sorted(set(nan + inf))

def peak_rss_kb(rusage):
    return rusage.ru_maxrss if rusage is not None else 0


def run_case(c, gouge, runs, quick):
    folder = os.path.join(runs, c["name"])
    out = os.path.join(folder, "out")
    if os.path.exists(folder):
        shutil.rmtree(folder)
    os.makedirs(folder)
    strain = (c["quick_strain"] or 0.2) if quick else (c["strain"] or 1.0)
    settings = dict(SMALL)
    settings["Protocol/Shear strain"] = "%g" % strain
    settings.update(c["settings"])
    argv = [gouge, "dem", SCENE, "--output", out]
    for k, v in settings.items():
        argv += ["--set", "%s=%s" % (k, v)]
    argv += c["args"]
    with open(os.path.join(folder, "stdout.txt"), "w") as so, open(os.path.join(folder, "stderr.txt"), "w") as se:
        start = time.time()
        proc = subprocess.Popen(argv, stdout=so, stderr=se, start_new_session=True)
        status, rusage, hung = None, None, False
        while True:
            pid, status, rusage = os.wait4(proc.pid, os.WNOHANG)
            if pid:
                break
            if time.time() - start > c["timeout"]:
                hung = True
                os.killpg(proc.pid, signal.SIGKILL)
                _, status, rusage = os.wait4(proc.pid, 0)
                break
            time.sleep(0.2)
        proc.returncode = -1  # reaped above
    wall = time.time() - start
    code = os.waitstatus_to_exitcode(status)
    stdout = open(os.path.join(folder, "stdout.txt")).read()
    stderr = open(os.path.join(folder, "stderr.txt")).read()
    r = dict(case=c["name"], settings=";".join("%s=%s" % kv for kv in c["settings"].items()) or "(defaults)",
             strain=strain, exit_code=code, wall_seconds=round(wall, 1),
             cpu_seconds=round(rusage.ru_utime + rusage.ru_stime, 1), peak_rss_mb=round(peak_rss_kb(rusage) / 1024, 1),
             status="", message="", energy_residual="", mu_s="", void_ratio="", nonfinite=[], problems=[])

    run_h5 = os.path.join(out, "run.h5")
    summary = {}
    if os.path.exists(run_h5):
        try:
            run = read_run(run_h5)
            summary = run["summary"].attrs
            if "timeseries/void_ratio" in run and run["timeseries/void_ratio"].size:
                r["void_ratio"] = float(run["timeseries/void_ratio"][-1])
        except Exception as e:  # an unreadable file, or one not a whole run.h5, is a finding too
            r["problems"].append("run.h5 unreadable: %s" % e)
    for name in sorted(os.listdir(out)) if os.path.isdir(out) else []:
        if name.endswith(".h5"):
            try:
                bad = non_finite(os.path.join(out, name))
            except Exception as e:
                bad = ["(unreadable: %s)" % e]
            r["nonfinite"] += ["%s:%s" % (name, b) for b in bad]
    r["status"] = str(summary.get("status", ""))
    for key in ("energy_residual", "mu_s"):
        if key in summary:
            r[key] = float(summary[key])
    first_error = next((l for l in stderr.splitlines() if l.strip()), "")
    r["message"] = (r["status"] or first_error or stdout.strip().splitlines()[-1:] and stdout.strip().splitlines()[-1]
                    or "")[:200]

    # Outcome.
    # checkpoint_unstable.h5 is the state at the failure; a NaN there is still a NaN in an
    # output file, but the outcome is the instability that put it there.
    in_results = [b for b in r["nonfinite"] if not b.startswith("checkpoint_unstable.h5:")]
    if len(in_results) < len(r["nonfinite"]):
        r["problems"].append("non-finite values in checkpoint_unstable.h5")
    if hung:
        outcome = "hang"
    elif in_results:
        outcome = "nan"
    elif code == 2:
        outcome = REFUSED
        if c["refuses"] and c["refuses"] not in stderr:
            r["problems"].append("the refusal does not name '%s'" % c["refuses"])
        if not re.search(r"'[^']+'|parameter", stderr):
            r["problems"].append("the refusal names no parameter")
        r["message"] = first_error[:200]
    elif code == 3 and r["status"].startswith("unstable: "):
        outcome = UNSTABLE
        if not os.path.exists(os.path.join(out, "checkpoint_unstable.h5")):
            r["problems"].append("no checkpoint_unstable.h5")
        if "last good checkpoint is" in stderr and not os.path.exists(os.path.join(out, "checkpoint.h5")):
            r["problems"].append("the message names a last good checkpoint.h5 that was never written")
    elif code == 3 and r["status"].startswith("unreliable: "):
        outcome = UNRELIABLE
        if isinstance(r["energy_residual"], float) and abs(r["energy_residual"]) < 0.01:
            r["problems"].append("unreliable with an audit that closes")
    elif code == 0 and r["status"] == "finished":
        outcome = FINISHED
        res, mu = r["energy_residual"], r["mu_s"]
        if not isinstance(res, float) or not abs(res) < 0.01:
            r["problems"].append("finished with energy residual %s" % res)
        if summary.get("critical_state_samples", 0) <= 0:
            r["problems"].append("finished without critical-state samples (no audit)")
        if not isinstance(mu, float) or not (0 <= mu < 5):
            r["problems"].append("finished with mu_s = %s" % mu)
        if r["void_ratio"] != "" and not (0 < r["void_ratio"] < 10):
            r["problems"].append("finished with void ratio %s" % r["void_ratio"])
    elif code == 0 and "--stop-after-steps" in c["args"] and r["status"] == "running":
        outcome = STOPPED
    else:
        outcome = "crash"
    r["outcome"] = outcome
    if outcome not in c["allowed"]:
        r["problems"].append("outcome '%s' not among the allowed %s" % (outcome, sorted(c["allowed"])))
    r["verdict"] = "BUG" if r["problems"] else "ok"
    with open(os.path.join(folder, "outcome.json"), "w") as f:
        json.dump(r, f, indent=1)
    return r


def fmt(x, spec):
    return (spec % x) if isinstance(x, float) else str(x)


def portable(text, runs):
    """A message as the table keeps it: no path of the machine that ran it."""
    return text.replace(ROOT + os.sep, "").replace(os.path.abspath(runs) + os.sep, "RUNS/")


def write_csv(path, results, runs):
    os.makedirs(os.path.dirname(path), exist_ok=True)
    with open(path, "w", newline="") as f:
        f.write("# made by: /usr/bin/python3 scripts/stability_matrix.py\n")
        w = csv.writer(f)
        w.writerow(["case", "settings", "shear_strain", "exit_code", "outcome", "status_or_message",
                    "energy_residual", "mu_s", "cpu_seconds", "peak_rss_mb", "verdict", "problems"])
        for r in results:
            w.writerow([r["case"], r["settings"], r["strain"], r["exit_code"], r["outcome"], portable(r["message"], runs)[:200],
                        fmt(r["energy_residual"], "%.3e"), fmt(r["mu_s"], "%.4f"), r["cpu_seconds"],
                        r["peak_rss_mb"], r["verdict"], " | ".join(r["problems"] + r["nonfinite"][:5])])


def markdown_table(results):
    """The table of docs/stability.md, from the recorded outcomes."""
    lines = ["| case | settings | strain | exit | outcome | energy residual | mu_s | cpu s | verdict |",
             "|---|---|---|---|---|---|---|---|---|"]
    short = {"the message names a last good checkpoint.h5 that was never written": "no checkpoint.h5 (A)",
             "non-finite values in checkpoint_unstable.h5": "NaN in checkpoint_unstable.h5 (B)"}
    for r in results:
        settings = r["settings"].replace(";", "; ").replace("|", "/")
        lines.append("| %s | %s | %g | %d | %s | %s | %s | %s | %s |" % (
            r["case"], settings, r["strain"], r["exit_code"], r["outcome"], fmt(r["energy_residual"], "%.2e"),
            fmt(r["mu_s"], "%.3f"), r["cpu_seconds"],
            r["verdict"] + "".join(": " + short.get(p, p) if i == 0 else ", " + short.get(p, p)
                                   for i, p in enumerate(r["problems"]))))
    return "\n".join(lines)


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--gouge", required=True)
    ap.add_argument("--runs", required=True)
    ap.add_argument("--quick", action="store_true", help="shear strain 0.2 instead of 1.0 (cases that need more keep it)")
    ap.add_argument("--only", action="append", default=[], help="run only these cases (repeatable)")
    ap.add_argument("--csv", default=os.path.join(ROOT, "docs", "stability", "dem_matrix.csv"))
    ap.add_argument("--table", action="store_true", help="run nothing; print the recorded outcomes as a markdown table")
    a = ap.parse_args()
    gouge = os.path.abspath(a.gouge)
    os.makedirs(a.runs, exist_ok=True)
    results = []
    for c in cases():
        recorded = os.path.join(a.runs, c["name"], "outcome.json")
        if os.path.exists(recorded):
            results.append(json.load(open(recorded)))
            continue
        if (a.only and c["name"] not in a.only) or (a.quick and c["full_only"]) or a.table:
            continue
        print("%-32s ..." % c["name"], end=" ", flush=True)
        r = run_case(c, gouge, a.runs, a.quick)
        print("%-10s exit %d  %6.1f s cpu  %s  %s" % (r["outcome"], r["exit_code"], r["cpu_seconds"], r["verdict"],
                                                  "; ".join(r["problems"])), flush=True)
        results.append(r)
    if a.table:
        print(markdown_table(results))
        return 0
    write_csv(a.csv, results, a.runs)
    bugs = [r["case"] for r in results if r["verdict"] != "ok"]
    print("%d cases, %d BUG%s" % (len(results), len(bugs), (": " + ", ".join(bugs)) if bugs else ""))
    return 1 if bugs else 0


if __name__ == "__main__":
    sys.exit(main())
