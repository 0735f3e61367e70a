#!/usr/bin/python3
"""The speed-accuracy study of the FE model's and the coarse-graining's knobs
(docs/accuracy-fe-cg.md).

    /usr/bin/python3 scripts/knob_study.py [--gouge BIN] [--runs DIR] [--only fe|cg]
                                           [--tables]

FE: `gouge fe examples/shear_layer_fe_small.prm` (4 x 40 Q2 cells, l = 4, 40 load steps,
a softening band), one knob changed at a time (Cells y, element degree, load steps,
Newton tolerance, linear solver, and Cells x as a check). Each run keeps its folder
DIR/fe/CASE (fe.h5, log.txt, result.json); the finest setting of each knob is its
reference. Read: the final mu* = -force_x/force_y, the peak mu*, and the band width of
the last step as `gouge fe` writes it (fe.h5 /load_steps/band_width, docs/continuum.md
section 6), recomputed here from /profiles as a check.

CG: `gouge cg output/quick/run.h5 --strain-window A:B --kernel K --width W --bootstrap 200
--no-vtk --no-snapshots` (the profiles and their errors are identical with and without
the per-snapshot fields; these only cost writing time). `gouge cg` has no snapshot
stride: fewer snapshots are taken by shortening the strain window 1:2 to 1:1.5, 1:1.25,
1:1.125. Each run keeps DIR/cg/CASE (fields.h5, log.txt, result.json). Read: for
velocity_x and spin over the layer interior (walls +- 13 >= the largest kernel support),
the noise = mean /profile_error, and the bias = RMS difference from the finest gaussian
(w = 0.5, whole window), both relative to the range of the reference profile.

A case whose result.json exists is not run again (resumable). Runs are serial; the CPU
time is the child's user + system time (resource.getrusage). Writes
docs/accuracy/fe_knobs.csv, cg_knobs.csv, fe_knobs.png, cg_knobs.png; --tables prints
the Markdown tables of docs/accuracy-fe-cg.md.
"""
import argparse
import csv
import json
import math
import os
import resource
import subprocess
import sys
import time
from pathlib import Path

import numpy as np

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "python"))
# By name: `gouge` here is the binary's path (run_fe, run_cg).
from gouge import FormatError, read_fe, read_fields, read_run, text  # noqa: E402

ROOT = Path(__file__).resolve().parent.parent
FE_SCENE = ROOT / "examples" / "shear_layer_fe_small.prm"
CG_RUN = ROOT / "output" / "quick" / "run.h5"
OUT = ROOT / "docs" / "accuracy"
MADE_BY = "# made by: /usr/bin/python3 scripts/knob_study.py"
TIMEOUT = 300
ENV = dict(os.environ, DEAL_II_NUM_THREADS="1", OMP_NUM_THREADS="1", OMPI_MCA_rmaps_base_oversubscribe="1")

# --- FE cases: (knob, setting, [--set ...]); the base scene is every knob's middle -----
FE_BASE = {"cells_y": "40", "degree": "2", "load_steps": "40", "newton_rtol": "1e-9",
           "linear_solver": "automatic (direct)", "cells_x": "4"}


def fe_cases():
    for n in ("8", "16", "32", "40", "64", "128", "256"):
        yield "cells_y", n, [] if n == "40" else [f"Geometry/Cells y={n}"]
    for p in ("1", "2", "3", "4"):
        yield "degree", p, [] if p == "2" else [f"Finite element/Displacement degree={p}",
                                                 f"Finite element/Rotation degree={p}"]
    for n in ("10", "20", "40", "80", "160", "320"):
        yield "load_steps", n, [] if n == "40" else [f"Loading/Load steps={n}"]
    for t in ("1e-4", "1e-5", "1e-6", "1e-7", "1e-8", "1e-9", "1e-10"):
        yield "newton_rtol", t, [] if t == "1e-9" else [f"Nonlinear solver/Relative tolerance={t}"]
    yield "linear_solver", "automatic (direct)", []
    yield "linear_solver", "direct", ["Linear solver/Type=direct"]
    for t in ("1e-12", "1e-8", "1e-6"):
        yield "linear_solver", f"iterative {t}", ["Linear solver/Type=iterative", f"Linear solver/Tolerance={t}"]
    for n in ("2", "4", "8"):
        yield "cells_x", n, [] if n == "4" else [f"Geometry/Cells x={n}"]
    # The 1e5-DoF example (64 x 128 cells, 702 s in docs/continuum.md section 7) with the
    # x-uniform band resolved by 2 cells along x: the cells_x knob above says x does not matter.
    yield "full_example_x2", "2 x 128", ["Geometry/Cells x=2", "Output/VTU interval=0"]
    # The knobs together: the cheapest settings found one at a time, against a fine run.
    yield "combined", "5 %: 2x40 Q2, 20 steps, rtol 1e-5", [
        "Geometry/Cells x=2", "Loading/Load steps=20", "Nonlinear solver/Relative tolerance=1e-5"]
    yield "combined", "1 %: 2x64 Q2, 80 steps, rtol 1e-6", [
        "Geometry/Cells x=2", "Geometry/Cells y=64", "Loading/Load steps=80",
        "Nonlinear solver/Relative tolerance=1e-6"]
    yield "combined", "fine: 2x128 Q2, 320 steps, rtol 1e-10", [
        "Geometry/Cells x=2", "Geometry/Cells y=128", "Loading/Load steps=320",
        "Nonlinear solver/Relative tolerance=1e-10"]


# The reference of each knob: its finest setting.
FE_REF = {"cells_y": "256", "degree": "4", "load_steps": "320", "newton_rtol": "1e-10",
          "linear_solver": "direct", "cells_x": "8", "full_example_x2": "2 x 128",
          "combined": "fine: 2x128 Q2, 320 steps, rtol 1e-10"}
FULL_SCENE = ROOT / "examples" / "shear_layer_fe.prm"
FE_REF_FALLBACK = {"degree": "3"}  # if degree 4 is refused


def case_name(sets):
    if not sets:
        return "base"
    s = "_".join(x.split("/")[1] for x in sets)
    return "".join(c if c.isalnum() or c in "=.-_" else "_" for c in s).replace("=", "")


def run_child(cmd, folder):
    """Run cmd with its log in folder; return (rc, cpu seconds, wall seconds, message)."""
    folder.mkdir(parents=True, exist_ok=True)
    before = resource.getrusage(resource.RUSAGE_CHILDREN)
    t0 = time.time()
    with open(folder / "log.txt", "w") as log:
        log.write(" ".join(map(str, cmd)) + "\n")
        log.flush()
        try:
            rc = subprocess.run(cmd, stdout=log, stderr=subprocess.STDOUT, env=ENV,
                                timeout=TIMEOUT).returncode
        except subprocess.TimeoutExpired:
            rc = 124
    after = resource.getrusage(resource.RUSAGE_CHILDREN)
    cpu = (after.ru_utime - before.ru_utime) + (after.ru_stime - before.ru_stime)
    return rc, cpu, time.time() - t0, log_message(folder, rc)


def log_message(folder, rc):
    """The warnings, cuts and failures a run printed (KINSOL's own banner lines left out)."""
    text = (folder / "log.txt").read_text(errors="replace").splitlines()
    msgs = []
    for l in text[1:]:
        low = l.lower().strip()
        if low.startswith("[kinsol error]") or low in ("kinsol",) or "maximum number of iterations" in low:
            continue
        if "profile errors:" in low:
            continue
        if "did not converge" in low:
            msgs.append("cut: " + l.strip().split(":")[0])
        elif "warning" in low or "error" in low or "stopped" in low or "fail" in low:
            msgs.append(l.strip())
    if rc == 124:
        msgs.append(f"timed out after {TIMEOUT} s")
    return " | ".join(dict.fromkeys(msgs))


def fwhm(y, f):
    """Band width of docs/continuum.md section 6: half-maximum crossings around the peak."""
    b, i = np.nanmin(f), int(np.nanargmax(f))
    half = b + (f[i] - b) / 2
    if not f[i] > b:
        return float("nan"), True
    touches = False
    j = i
    while j > 0 and f[j - 1] > half:
        j -= 1
    if j == 0:
        yl, touches = y[0], True
    else:
        yl = y[j - 1] + (half - f[j - 1]) * (y[j] - y[j - 1]) / (f[j] - f[j - 1])
    j = i
    while j < len(f) - 1 and f[j + 1] > half:
        j += 1
    if j == len(f) - 1:
        yr, touches = y[-1], True
    else:
        yr = y[j] + (half - f[j]) * (y[j + 1] - y[j]) / (f[j + 1] - f[j])
    return float(yr - yl), touches


def read(reader, path):
    """The file by its reader, or the study stops naming what is wrong with it."""
    try:
        return reader(path)
    except FormatError as e:
        sys.exit(f"knob_study.py: {e}")


def fe_read(folder):
    r = {}
    path = folder / "fe.h5"
    if not path.exists():
        return r
    f = read(read_fe, path)
    r["status"] = text(f.attrs["status"])
    ls = f["load_steps"]
    mu = ls["friction"]
    bw = ls["band_width"]
    ux = ls["top_displacement_x"]
    r["steps"] = int(len(mu) - 1)
    r["final_displacement"] = float(ux[-1])
    r["cuts"] = int(np.sum(ls["cuts"] > 0))
    r["newton_iterations"] = int(np.sum(ls["newton_iterations"]))
    r["friction_final"] = float(mu[-1])
    r["friction_peak"] = float(np.max(mu))
    r["band_width_final"] = float(bw[-1])
    late = ux >= 0.9 * ux[-1]
    r["band_width_late_mean"] = float(np.mean(bw[late]))
    y = f["profiles/y"]
    inc = f["profiles/plastic_strain_increment"][-1]
    prof = inc if np.nanmax(inc) > 0 else f["profiles/shear_strain_rate"][-1]
    w, touches = fwhm(y, prof)
    r["band_width_py"] = w
    r["band_touches_wall"] = touches
    return r


def dofs_of(folder):
    for l in (folder / "log.txt").read_text(errors="replace").splitlines():
        if "DoFs" in l:
            return int(l.split(":")[1].split("DoFs")[0].strip().replace(" ", ""))
    return ""


def run_fe(gouge, runs):
    rows, seen = [], {}
    for knob, setting, sets in fe_cases():
        scene = FULL_SCENE if knob == "full_example_x2" else FE_SCENE
        name = case_name(sets) if scene == FE_SCENE else "full_example_" + case_name(sets)
        folder = runs / "fe" / name
        # The study measured every knob on the mesh as given ('Cells x' included), before
        # gouge fe solved x-uniform layers on 2 cells along x by default.
        cmd = [gouge, "fe", scene, "--output", folder, "--set", "Geometry/Reduce uniform x=false"]
        for s in sets:
            cmd += ["--set", s]
        cmd = [str(c) for c in cmd]
        res = folder / "result.json"
        if name not in seen and not res.exists():
            print(f"fe {name} ...", flush=True)
            rc, cpu, wall, msg = run_child(cmd, folder)
            json.dump({"rc": rc, "cpu_s": cpu, "wall_s": wall, "message": msg}, open(res, "w"))
            print(f"   rc {rc} cpu {cpu:.1f} s  {msg}", flush=True)
        seen[name] = True
        if not res.exists():
            continue
        row = {"knob": knob, "setting": setting, "case": name}
        row.update(json.load(open(res)))
        row["message"] = log_message(folder, row["rc"])
        row.update(fe_read(folder))
        row["dofs"] = dofs_of(folder)
        row["command"] = f"gouge fe examples/{scene.name} --output OUT --set 'Geometry/Reduce uniform x=false'" + "".join(
            f" --set '{s}'" for s in sets)
        rows.append(row)
    # relative errors against each knob's reference
    for knob in FE_REF:
        mine = [r for r in rows if r["knob"] == knob]
        ok = {r["setting"]: r for r in mine if r["rc"] == 0 and "friction_final" in r}
        ref = ok.get(FE_REF[knob]) or ok.get(FE_REF_FALLBACK.get(knob, ""))
        for r in mine:
            r["reference"] = ref["setting"] if ref else ""
            for q in ("friction_final", "friction_peak", "band_width_final", "band_width_late_mean"):
                if ref and q in r and r["rc"] == 0:
                    r["err_" + q] = abs(r[q] - ref[q]) / abs(ref[q])
    return rows


# --- CG cases ----------------------------------------------------------------------------
CG_WINDOWS = (("1:2", 1), ("1:1.5", 2), ("1:1.25", 4), ("1:1.125", 8))  # (window, 1/fraction)
CG_WIDTHS = ("0.5", "1", "2", "4")
CG_REF = ("gaussian", "0.5", "1:2")
INTERIOR_MARGIN = 13.0  # >= the widest support: Lucy at w = 4 (12.96), gaussian w = 4 cut at 3 (12)
CG_FIELDS = ("velocity_x", "spin")


def cg_cases():
    for window, _ in CG_WINDOWS:
        for w in CG_WIDTHS:
            yield "gaussian", w, window
    for kernel in ("lucy", "heaviside"):
        for w in CG_WIDTHS:
            yield kernel, w, "1:2"
    # stationarity check: the second half of the window (the first half is above)
    yield "gaussian", "1", "1.5:2"


def cg_profiles(folder):
    f = read(read_fields, folder / "fields.h5")
    out = {"y": f["profile/y"], "snapshots": int(len(f["window/shear_strain"])),
           "support": float(f.attrs["support_1d"]), "bins": int(f.attrs["profile_bins"])}
    for q in CG_FIELDS:
        out[q] = f["profile/" + q]
        out[q + "_err"] = f["profile_error/" + q] if "profile_error" in f else np.full_like(out[q], np.nan)
    return out


def run_cg(gouge, runs):
    f = read(read_run, CG_RUN)
    t = f["timeseries"]
    g = t["shear_strain"]
    m = (g >= 1) & (g <= 2)
    lo = float(np.mean(t["plate_bottom_y"][m])) + INTERIOR_MARGIN
    hi = float(np.mean(t["plate_top_y"][m])) - INTERIOR_MARGIN
    gap = float(np.mean(t["plate_top_y"][m] - t["plate_bottom_y"][m]))
    params = text(f.attrs["parameters"])
    v0 = float([l for l in params.splitlines() if "set Shear velocity" in l][0].split("=")[1].split("#")[0])
    # the scales of `gouge compare` (docs/coupling.md): V = 2 v0 for velocity, V/H for spin
    scale = {"velocity_x": 2 * v0, "spin": 2 * v0 / gap}
    rows, profiles = [], {}
    for kernel, w, window in cg_cases():
        name = f"{kernel}_w{w}_s{window.replace(':', '-')}"
        folder = runs / "cg" / name
        cmd = [gouge, "cg", CG_RUN, "--strain-window", window, "--kernel", kernel, "--width", w,
               "--bootstrap", "200", "--no-vtk", "--no-snapshots", "--output", folder]
        cmd = [str(c) for c in cmd]
        res = folder / "result.json"
        if not res.exists():
            print(f"cg {name} ...", flush=True)
            rc, cpu, wall, msg = run_child(cmd, folder)
            json.dump({"rc": rc, "cpu_s": cpu, "wall_s": wall, "message": msg}, open(res, "w"))
            print(f"   rc {rc} cpu {cpu:.1f} s  {msg}", flush=True)
        row = {"kernel": kernel, "width": float(w), "strain_window": window, "case": name}
        row.update(json.load(open(res)))
        row["message"] = log_message(folder, row["rc"])
        row["command"] = (f"gouge cg output/quick/run.h5 --strain-window {window} --kernel {kernel} "
                          f"--width {w} --bootstrap 200 --no-vtk --no-snapshots --output OUT")
        if row["rc"] == 0:
            p = cg_profiles(folder)
            profiles[(kernel, w, window)] = p
            row.update(snapshots=p["snapshots"], support=p["support"], bins=p["bins"])
            if p["support"] > INTERIOR_MARGIN + 1e-9:
                print(f"warning: {name}: support {p['support']} beyond the interior margin", file=sys.stderr)
        rows.append(row)
    ref = profiles.get(CG_REF)
    for r in rows:
        r["interior"] = f"{lo:.2f}:{hi:.2f}"
        p = profiles.get((r["kernel"], f"{r['width']:g}", r["strain_window"]))
        if p is None or ref is None:
            continue
        for q in CG_FIELDS:
            yi = ref["y"][(ref["y"] >= lo) & (ref["y"] <= hi)]
            fr = np.interp(yi, ref["y"], ref[q])
            span = float(np.nanmax(fr) - np.nanmin(fr))
            m = (p["y"] >= lo) & (p["y"] <= hi)
            f = np.interp(yi, p["y"], p[q])
            r[q + "_range"] = span
            r[q + "_noise_scaled"] = float(np.nanmean(p[q + "_err"][m])) / scale[q]
            r[q + "_bias_scaled"] = float(np.sqrt(np.nanmean((f - fr) ** 2))) / scale[q]
            r[q + "_noise"] = float(np.nanmean(p[q + "_err"][m])) / span
            r[q + "_bias"] = float(np.sqrt(np.nanmean((f - fr) ** 2))) / span
            # what the reference's own noise alone puts into the bias
            r[q + "_ref_noise"] = float(np.sqrt(np.nanmean(np.interp(yi, ref["y"], ref[q + "_err"]) ** 2))) / span
    return rows


def write_csv(path, rows, fields):
    with open(path, "w", newline="") as fh:
        fh.write(MADE_BY + " --gouge BIN --runs DIR\n")
        w = csv.DictWriter(fh, fieldnames=fields, extrasaction="ignore")
        w.writeheader()
        for r in rows:
            w.writerow({k: (f"{r[k]:.6g}" if isinstance(r.get(k), float) else r.get(k, "")) for k in fields})


FE_FIELDS = ["knob", "setting", "rc", "status", "message", "cpu_s", "wall_s", "dofs", "steps", "cuts",
             "newton_iterations", "friction_final", "err_friction_final", "friction_peak", "err_friction_peak",
             "band_width_final", "err_band_width_final", "band_width_late_mean", "err_band_width_late_mean",
             "band_width_py", "band_touches_wall", "reference", "command"]
CG_FIELDS_CSV = ["kernel", "width", "strain_window", "snapshots", "rc", "message", "cpu_s", "wall_s", "bins",
                 "support", "interior", "velocity_x_noise", "velocity_x_bias", "velocity_x_ref_noise",
                 "spin_noise", "spin_bias", "spin_ref_noise", "velocity_x_range", "spin_range",
                 "velocity_x_noise_scaled", "velocity_x_bias_scaled", "spin_noise_scaled", "spin_bias_scaled",
                 "command"]


def plot_fe(rows, path):
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    fig, axes = plt.subplots(1, 2, figsize=(12, 5))
    marks = dict(zip(FE_REF, "osD^vx*P"))
    for ax, q, title in ((axes[0], "err_friction_final", "final friction mu*"),
                         (axes[1], "err_band_width_final", "final band width")):
        for knob in FE_REF:
            pts = [(r["cpu_s"], r[q], r["setting"]) for r in rows
                   if r["knob"] == knob and r.get(q) not in (None, "") and r[q] > 0]
            if not pts:
                continue
            x, y, s = zip(*pts)
            ax.plot(x, y, marks[knob], label=knob, ms=7, alpha=0.8)
            for xi, yi, si in pts:
                ax.annotate(si.split(":")[0].replace("iterative ", "it ").replace(" (direct)", ""), (xi, yi),
                            fontsize=7, xytext=(3, 3), textcoords="offset points")
        ax.set_xscale("log")
        ax.set_yscale("log")
        ax.axhline(0.01, color="0.6", lw=0.8, ls="--")
        ax.axhline(0.05, color="0.6", lw=0.8, ls=":")
        ax.set_xlabel("CPU time of the run (s)")
        ax.set_ylabel("relative error vs the knob's finest setting")
        ax.set_title(f"gouge fe, shear_layer_fe_small: {title}")
        ax.grid(True, which="both", alpha=0.3)
    axes[0].legend(fontsize=8)
    fig.text(0.5, 0.005, "references (error 0) not drawn; dashed 1 %, dotted 5 %", ha="center", fontsize=8)
    fig.tight_layout()
    fig.savefig(path, dpi=110)


def plot_cg(rows, path):
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    fig, axes = plt.subplots(1, 2, figsize=(12, 5))
    kmark = {"gaussian": "o", "lucy": "s", "heaviside": "^"}
    colors = {"1:2": "C0", "1:1.5": "C1", "1:1.25": "C2", "1:1.125": "C3", "1.5:2": "C4"}
    for ax, q in zip(axes, CG_FIELDS):
        for r in rows:
            if r.get(q + "_noise") is None:
                continue
            e = max(r[q + "_noise"], r[q + "_bias"])
            ax.plot(r["cpu_s"], e, kmark[r["kernel"]], color=colors[r["strain_window"]], ms=7, alpha=0.8)
            ax.annotate(f"{r['width']:g}", (r["cpu_s"], e), fontsize=7, xytext=(3, 3), textcoords="offset points")
        ax.set_xscale("log")
        ax.set_yscale("log")
        ax.axhline(0.05, color="0.6", lw=0.8, ls=":")
        ax.set_xlabel("CPU time of gouge cg (s)")
        ax.set_ylabel("max(noise, bias) / profile range")
        ax.set_title(f"gouge cg, quick run, {q} (label: width / R0)")
        ax.grid(True, which="both", alpha=0.3)
    from matplotlib.lines import Line2D
    h = [Line2D([], [], ls="", marker=m, color="k", label=k) for k, m in kmark.items()]
    h += [Line2D([], [], ls="", marker="o", color=c, label=f"window {w} ({n} snapshots)")
          for (w, c), n in zip(colors.items(), (49, 24, 12, 6, 25))]
    axes[0].legend(handles=h, fontsize=8)
    fig.tight_layout()
    fig.savefig(path, dpi=110)


def fmt(x, p=4):
    if x in (None, ""):
        return "–"
    if isinstance(x, float):
        return f"{x:.{p}g}"
    return str(x)


def print_tables(fe_rows, cg_rows):
    for knob in FE_REF:
        print(f"\n#### {knob}\n")
        print("| setting | status | CPU s | DoFs | μ* final | err | μ* peak | err | band width | err | cuts |")
        print("|---|---|---|---|---|---|---|---|---|---|---|")
        for r in fe_rows:
            if r["knob"] != knob:
                continue
            st = r.get("status", "") if r["rc"] == 0 else f"exit {r['rc']}: {r.get('message', '')}"
            print(f"| {r['setting']} | {st} | {r['cpu_s']:.2f} | {r.get('dofs', '')} | {fmt(r.get('friction_final'), 6)} | "
                  f"{fmt(r.get('err_friction_final'), 2)} | {fmt(r.get('friction_peak'), 6)} | "
                  f"{fmt(r.get('err_friction_peak'), 2)} | {fmt(r.get('band_width_final'))} | "
                  f"{fmt(r.get('err_band_width_final'), 2)} | {r.get('cuts', '')} |")
    print("\n#### cg\n")
    print("| kernel | w/R0 | window | snapshots | CPU s | u_x noise | u_x bias | spin noise | spin bias | spin noise / (V/H) | spin bias / (V/H) |")
    print("|---|---|---|---|---|---|---|---|---|---|---|")
    for r in cg_rows:
        print(f"| {r['kernel']} | {r['width']:g} | {r['strain_window']} | {r.get('snapshots', '')} | {r['cpu_s']:.2f} | "
              + " | ".join(f"{100 * r[k]:.2f} %" if isinstance(r.get(k), float) else "–" for k in
                           ("velocity_x_noise", "velocity_x_bias", "spin_noise", "spin_bias",
                            "spin_noise_scaled", "spin_bias_scaled")) + " |")


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--gouge", default=str(ROOT / "build" / "apps" / "gouge"))
    ap.add_argument("--runs", default="/tmp/knob_runs")
    ap.add_argument("--only", choices=("fe", "cg"))
    ap.add_argument("--tables", action="store_true")
    a = ap.parse_args()
    runs = Path(a.runs)
    OUT.mkdir(parents=True, exist_ok=True)
    fe_rows = cg_rows = []
    if a.only in (None, "fe"):
        fe_rows = run_fe(a.gouge, runs)
        write_csv(OUT / "fe_knobs.csv", fe_rows, FE_FIELDS)
        plot_fe(fe_rows, OUT / "fe_knobs.png")
    if a.only in (None, "cg"):
        cg_rows = run_cg(a.gouge, runs)
        write_csv(OUT / "cg_knobs.csv", cg_rows, CG_FIELDS_CSV)
        plot_cg(cg_rows, OUT / "cg_knobs.png")
    if a.tables:
        print_tables(fe_rows, cg_rows)
    tot = sum(r["cpu_s"] for r in fe_rows) + sum(r["cpu_s"] for r in cg_rows)
    print(f"total CPU of the runs listed: {tot:.0f} s")


if __name__ == "__main__":
    main()
