#!/usr/bin/python3
"""python/gouge on files gouge makes: a 150-disk run (in-run fields, probe), its cg
fields and a small FE run, made with gouge.run(); each reader returns what the file holds
(checked against h5py directly and against the run's own relations: the shear stage's
rows are the ones with stage 2, every file carries the run's id), and refuses a file of another format, a truncated one, an absent one and one
that lacks a required group or whose series differ in length, naming the role, the path
and what is wrong. gouge.walk gives every object of any HDF5 file as h5py holds it.

usage: test_python_reader.py GOUGE SOURCE_DIR
"""
import os
import shutil
import subprocess
import sys
import tempfile

import h5py
import numpy as np

gouge_binary, source = sys.argv[1], sys.argv[2]
sys.path.insert(0, os.path.join(source, "python"))
sys.path.insert(0, os.path.join(source, "tests", "scripts"))
from checks import check, finish  # noqa: E402
import gouge  # noqa: E402


def refused(reader, path, *fragments):
    try:
        reader(path)
    except gouge.FormatError as e:
        missing = [f for f in fragments if f not in str(e)]
        check(not missing, f"{reader.__name__}({os.path.basename(path)}) names {fragments}: '{e}'")
        return
    check(False, f"{reader.__name__}({path}) was not refused")


def h5py_objects(path):
    """{name: (dataset's value or None, attributes)} of every object, by h5py directly."""
    with h5py.File(path, "r") as f:
        out = {"/": (None, dict(f.attrs))}
        f.visititems(lambda name, obj: out.__setitem__(
            "/" + name, (obj[()] if isinstance(obj, h5py.Dataset) else None, dict(obj.attrs))))
    return out


def same_value(a, b):
    if a is None or b is None:
        return a is None and b is None
    a, b = np.asarray(a), np.asarray(b)
    return a.shape == b.shape and (a.tobytes() == b.tobytes() if a.dtype.kind in "fiub" else bool(np.all(a == b)))


def walk_whole(path):
    return list(gouge.walk(path))


def check_walk(run_path, fields_path, tmp):
    """walk() on gouge's files and on an HDF5 file of no Gouge format."""
    for path in (run_path, fields_path):
        walked = list(gouge.walk(path))
        names = [name for name, _, _ in walked]
        want = h5py_objects(path)
        check(names[0] == "/" and sorted(names) == sorted(want), f"walk({os.path.basename(path)}): "
              f"{len(names)} objects, the root first, as h5py lists them")
        parts = [name.strip("/").split("/") if name != "/" else [] for name in names]
        check(parts == sorted(parts), "depth first, members in name order")
        check(all(same_value(value, want[name][0]) for name, value, _ in walked),
              "each dataset's value (None for a group)")
        check(all(attrs.keys() == want[name][1].keys() and all(same_value(attrs[k], want[name][1][k]) for k in attrs)
                  for name, _, attrs in walked), "each object's attributes")
    raw = dict((name, attrs) for name, _, attrs in gouge.walk(run_path))
    check(raw["/summary"]["status"] == h5py_objects(run_path)["/summary"][1]["status"],
          f"attributes as stored (not decoded): {raw['/summary']['status']!r}")
    plain = os.path.join(tmp, "plain.h5")
    with h5py.File(plain, "w") as f:
        f["b/x"] = np.array([1.0, np.nan])
        f["a"] = np.arange(3)
        f["b"].attrs["k"] = np.inf
        f["s"] = "text"
    walked = list(gouge.walk(plain))
    check([n for n, _, _ in walked] == ["/", "/a", "/b", "/b/x", "/s"], "any HDF5 file, no format asked")
    check(walked[4][1].dtype == h5py.File(plain, "r")["s"].dtype and walked[4][1].shape == (),
          "a scalar string keeps its stored type")


with tempfile.TemporaryDirectory() as tmp:
    run = gouge.run("dem", os.path.join(source, "examples", "shear_cell_quick.prm"),
                    "--set", "Cell/Number of disks=150", "--set", "Cell/Cell length=24",
                    "--set", "Protocol/Compression time=300", "--set", "Protocol/Relaxation maximum time=1500",
                    "--set", "Protocol/Shear strain=0.2", "--set", "Protocol/Elastic probe=true",
                    "--set", "Output/In-run fields=true", "--set", "Output/VTK=false",
                    output=os.path.join(tmp, "run"), gouge=gouge_binary)
    path = os.path.join(tmp, "run", "run.h5")
    with h5py.File(path, "r") as f:
        stage = f["timeseries/stage"][()]
        mu = f["timeseries/mu_eff"][()]
        check(np.array_equal(run.series("mu_eff"), mu[stage == 2]), "series() is the shear stage's rows")
        check(np.array_equal(run.series("mu_eff", None), mu), "series(stage=None) is every row")
        check(np.array_equal(run.rows(gouge.Stage.PROBE), stage == 4), "Stage.PROBE is stage 4")
        check(run.run_id == f.attrs["run_id"].decode() if isinstance(f.attrs["run_id"], bytes)
              else run.run_id == f.attrs["run_id"], "run_id")
        names = sorted(f["snapshots"])
        check(run.snapshot_names() == names, f"{len(names)} snapshots named")
        last = run.snapshot(-1)
        check(np.array_equal(last["particles/position"], f[f"snapshots/{names[-1]}/particles/position"][()]),
              "snapshot(-1) reads the last snapshot's positions")
        check(run.snapshot_attrs() == [dict(f["snapshots/" + n].attrs) for n in names],
              "snapshot_attrs(): each snapshot's attributes, read with the file")
    check(run.status == "finished", f"status {run.status}")
    # One statistics module: Python's block average of the critical state's mu* is the C++ one's.
    summary = run["summary"].attrs
    strain, mu_shear = run.series("shear_strain"), run.series("mu_eff")
    window = mu_shear[strain >= summary["critical_state_start_strain"]]
    mean, error, _ = gouge.block_average(window)
    check(len(window) == summary["critical_state_samples"], f"the critical state's {len(window)} samples")
    check(abs(mean - summary["mu_s"]) <= 1e-12 * abs(summary["mu_s"]) and
          abs(error - summary["mu_s_err"]) <= 1e-12 * summary["mu_s_err"],
          f"gouge.block_average {mean}, {error} is /summary mu_s, mu_s_err {summary['mu_s']}, {summary['mu_s_err']}")
    with h5py.File(path, "r") as f:
        check(run.probe is not None and run.probe["shear_modulus"] == f["probe"].attrs["shear_modulus"],
              "the probe's attributes")
    check(run.attrs["format"] == gouge.FORMATS["run"], "format attribute")

    fields = gouge.read_fields(os.path.join(tmp, "run", "fields.h5"))
    check(fields.attrs["run_id"] == run.run_id, "the in-run fields carry the run's id")
    check(fields["profile/y"].shape == fields["profile/velocity_x"].shape, "profile arrays of one length")
    cg = gouge.run("cg", path, "--strain-window", "0.1:1e9", "--no-vtk", "--bootstrap", "50",
                   output=os.path.join(tmp, "cg"), gouge=gouge_binary)
    check(cg.attrs["run_id"] == run.run_id and "profile_error" in cg, "cg's fields, with errors")

    fe = gouge.run("fe", os.path.join(source, "examples", "shear_layer_fe_small.prm"),
                   output=os.path.join(tmp, "fe"), gouge=gouge_binary)
    check(fe.attrs["status"] == "completed", f"fe status {fe.attrs['status']}")
    steps = fe["load_steps/step"]
    check(fe["profiles/stress_xy"].shape == (len(steps), len(fe["profiles/y"])), "fe profiles: steps x levels")
    check(isinstance(gouge.read(os.path.join(tmp, "fe", "fe.h5")), gouge.Group), "read() by format")

    check_walk(path, os.path.join(tmp, "cg", "fields.h5"), tmp)

    # Every file carries the version of the gouge that wrote it (docs/install.md, "Version").
    version = subprocess.run([gouge_binary, "--version"], capture_output=True, text=True, check=True).stdout.split()[1]
    check(version.count(".") == 2, f"gouge --version gives MAJOR.MINOR.PATCH: '{version}'")
    for made in (path, os.path.join(tmp, "run", "checkpoint.h5"), os.path.join(tmp, "run", "fields.h5"),
                 os.path.join(tmp, "cg", "fields.h5"), os.path.join(tmp, "fe", "fe.h5")):
        root = dict(next(iter(gouge.walk(made)))[2])
        check(gouge.text(root.get("gouge_version", "")) == version, f"{made}: gouge_version {root.get('gouge_version')}")
    for prm in (os.path.join(tmp, "run", "used_parameters.prm"), os.path.join(tmp, "fe", "used_parameters.prm")):
        with open(prm) as f:
            first = f.readline().strip()
        check(first == f"# Written by gouge {version}", f"{prm} begins '{first}'")

    # Refusals: another format, truncated, absent, a required group missing.
    refused(gouge.read_fields, path, "FIELDS.h5", path, "gouge-dem-run 1", "gouge-cg-fields 1")
    refused(gouge.read_calibration, os.path.join(tmp, "fe", "fe.h5"), "CALIBRATION.h5", "gouge-fe")
    truncated = os.path.join(tmp, "truncated.h5")
    with open(path, "rb") as src, open(truncated, "wb") as dst:
        dst.write(src.read(os.path.getsize(path) // 3))
    refused(gouge.read_run, truncated, "RUN.h5", truncated, "cannot be read as HDF5")
    refused(gouge.read_run, os.path.join(tmp, "absent.h5"), "RUN.h5", "no such file")
    refused(gouge.read, os.path.join(tmp, "absent.h5"), "absent.h5", "no such file")
    refused(walk_whole, truncated, truncated, "cannot be read as HDF5")
    refused(walk_whole, os.path.join(tmp, "absent.h5"), "no such file")
    broken = os.path.join(tmp, "broken.h5")
    shutil.copy(path, broken)
    with h5py.File(broken, "a") as f:
        del f["summary"]
    refused(gouge.read_run, broken, "RUN.h5", "/summary", "gouge-dem-run 1")
    short = os.path.join(tmp, "short_series.h5")
    shutil.copy(path, short)
    with h5py.File(short, "a") as f:
        mu = f["timeseries/mu_eff"][()]
        del f["timeseries/mu_eff"]
        f["timeseries/mu_eff"] = mu[:-1]
    refused(gouge.read_run, short, "RUN.h5", "/timeseries/mu_eff", f"expected {len(mu)} rows")
    with h5py.File(broken, "a") as f:
        f.attrs["format"] = "gouge-dem-run 2"
    refused(gouge.read_run, broken, "format is 'gouge-dem-run 2'")
    try:
        gouge.run("cg", os.path.join(tmp, "absent.h5"), output=os.path.join(tmp, "cg2"), gouge=gouge_binary)
        check(False, "gouge.run of a failing command raises")
    except gouge.CommandError as e:
        check(e.returncode == 2, f"CommandError with the exit code 2: {e}")
finish()
