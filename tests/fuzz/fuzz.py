#!/usr/bin/env python3
"""The deterministic fuzz tier (docs/testing.md, "Fuzz tier").

Runs gouge (best the ASan/UBSan build, with the FE model) on hostile inputs: --set
overrides and parameter-file texts of dem and fe, command-line flags of every command,
and corrupted run.h5, fields.h5, fe.h5 and checkpoint.h5. The fixed corpus
(corpus.py: the inputs that found the defects of the reliability issue) runs first,
then cases drawn from a seeded generator, the same for the same --seed and --cases.

Every case must hold:
  - no signal, no sanitizer report, no hang (each case under --timeout);
  - an exit code in 0..3, and 2 (bad input) rather than 1 for a refused input;
  - no NaN or Inf in any file a run wrote: run.h5, checkpoint.h5, fe.h5 and
    summary.h5 in full; fields.h5, compare.h5 and calibration.h5 hold NaN only as their
    documented 'undefined' marker, and never Inf.

usage: fuzz.py --gouge PATH [--work DIR] [--seed S] [--cases N] [--jobs J]
               [--timeout SECONDS] [--keep]
Prints one line per failing case with the command that reproduces it, a summary of the
outcomes, and exits 1 if any case failed.
"""
import argparse
import concurrent.futures
import json
import os
import random
import shutil
import signal
import subprocess
import sys
import tempfile
import time

import h5py
import numpy as np

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import corpus  # noqa: E402

SOURCE = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
sys.path.insert(0, os.path.join(SOURCE, "scripts"))
from h5_finite import non_finite  # noqa: E402

# The small DEM scene every dem case starts from: about a second of model setup.
SMALL_DEM = [
    "Cell/Number of disks=100", "Cell/Cell length=20", "Protocol/Compression time=300",
    "Protocol/Relaxation maximum time=1500", "Protocol/Shear strain=0.03", "Output/Samples per unit strain=2000",
    "Output/Snapshots per unit strain=300", "Output/Progress interval=0", "Output/VTK=false",
]
# Steps a generated dem case runs at most: its validation and first steps are what
# the fuzzing is after, and the cap keeps a long but valid scene from timing out.
STEP_CAP = "4000"
# The small FE scene: a few load steps of the 4 x 40 layer.
SMALL_FE = ["Loading/Load steps=4", "Loading/Final top displacement=0.04", "Geometry/Cells y=10",
            "Output/VTU interval=0"]

HOSTILE_REALS = ["0", "-1", "-0", "1e-320", "1e-300", "1e-101", "1e-99", "1e99", "1e100", "1e101", "1e300",
                 "1e308", "1.8e308", "nan", "inf", "-inf", "", "abc", "1e", "0x10", "1,5", "  2  ", "7" * 400]
HOSTILE_INTS = ["0", "-1", "1", "2147483647", "2147483648", "-2147483649", "99999999999999999999", "1.5", "nan",
                ""]
FLAG_VALUES = ["0", "-1", "1", "1e308", "-1e308", "1e-320", "nan", "inf", "", "abc", "3:1", "1:", ":",
               "-1e308:1e308", "0x0", "4096x4096", "1x1", "all", "none", "gaussian", "9" * 30]
CG_FLAGS = ["--kernel", "--width", "--cutoff", "--grid", "--profile-bins", "--window", "--strain-window",
            "--y-range", "--bootstrap", "--fields"]
COMPARE_FLAGS = ["--replicates", "--seed", "--gap-tolerance", "--run"]
DEM_FLAGS = ["--threads", "--stop-after-steps", "--output"]

SANITIZER_MARKS = ["ERROR: AddressSanitizer", "ERROR: LeakSanitizer", "runtime error:", "SUMMARY: UndefinedBehavior",
                   "AddressSanitizer:DEADLYSIGNAL"]
# Files whose format marks an undefined value NaN (docs/data-format-*.md).
NAN_ALLOWED = {"fields.h5", "compare.h5", "calibration.h5", "summary.h5"}


def entries(prm_text):
    """The 'Section/Entry' names and kinds ('real', 'int', 'other') of a --print-parameters text."""
    out, section = [], []
    for line in prm_text.splitlines():
        s = line.strip()
        if s.startswith("subsection "):
            section.append(s[len("subsection "):])
        elif s == "end":
            section.pop()
        elif s.startswith("set "):
            name, _, value = s[4:].partition("=")
            value = value.strip()
            kind = "other"
            try:
                int(value)
                kind = "int"
            except ValueError:
                try:
                    float(value)
                    kind = "real"
                except ValueError:
                    pass
            out.append(("/".join(section + [name.strip()]), kind))
    return out


class Case:
    def __init__(self, name, kind, argv, out, bad_input=True):
        self.name, self.kind, self.argv, self.out = name, kind, argv, out
        self.bad_input = bad_input  # exit 1 is a failure: a refused input must be 2


def run(gouge, argv, timeout, env, cwd=None):
    start = time.time()
    p = subprocess.Popen([gouge] + argv, stdout=subprocess.PIPE, stderr=subprocess.PIPE, env=env, cwd=cwd,
                         start_new_session=True)
    try:
        out, err = p.communicate(timeout=timeout)
        return p.returncode, out.decode(errors="replace"), err.decode(errors="replace"), time.time() - start, False
    except subprocess.TimeoutExpired:
        os.killpg(p.pid, signal.SIGKILL)
        out, err = p.communicate()
        return None, out.decode(errors="replace"), err.decode(errors="replace"), time.time() - start, True


def h5_states(folder):
    """{path: (size, mtime)} of the HDF5 files under a folder."""
    out = {}
    for root, _, files in os.walk(folder):
        for f in files:
            if f.endswith(".h5"):
                st = os.stat(os.path.join(root, f))
                out[os.path.join(root, f)] = (st.st_size, st.st_mtime_ns)
    return out


def judge(case, rc, err, timed_out, before):
    problems = []
    if timed_out:
        problems.append("hang (timeout)")
    elif rc < 0:
        problems.append("signal %d" % -rc)
    elif rc not in (0, 1, 2, 3):
        problems.append("exit %d" % rc)
    elif rc == 1 and case.bad_input:
        problems.append("exit 1 for an input it should refuse with 2")
    for mark in SANITIZER_MARKS:
        if mark in err:
            problems.append("sanitizer: " + mark)
            break
    if "Stacktrace" in err or "terminate called" in err:
        problems.append("uncaught exception or deal.II stack trace")
    if os.path.isdir(case.out):
        for root, _, files in os.walk(case.out):
            for f in files:
                if not f.endswith(".h5") or f.endswith(".partial"):
                    continue
                path = os.path.join(root, f)
                if before.get(path) == h5_states(root).get(path):
                    continue  # an input the case left as it was (a corrupted file it refused)
                try:
                    nan, inf = non_finite(path)
                except Exception as e:  # a file a run left that does not even open
                    problems.append("unreadable output %s (%s)" % (os.path.relpath(path, case.out), e))
                    continue
                if inf or (nan and f not in NAN_ALLOWED):
                    problems.append("non-finite in %s: %s" % (os.path.relpath(path, case.out), (inf + nan)[:3]))
    return problems


def shell_line(gouge, argv):
    import shlex
    return " ".join(shlex.quote(a) for a in [gouge] + argv)


class Fuzzer:
    def __init__(self, args):
        self.args = args
        self.gouge = os.path.abspath(args.gouge)
        self.work = args.work or tempfile.mkdtemp(prefix="gouge_fuzz_")
        os.makedirs(self.work, exist_ok=True)
        self.rng = random.Random(args.seed)
        self.env = dict(os.environ)
        # Full stacks for the leak checker, so that what OpenMPI leaks in MPI_Init is
        # matched by lsan.supp (its libraries have no frame pointers to unwind fast).
        self.env.setdefault("ASAN_OPTIONS", "detect_leaks=1:fast_unwind_on_malloc=0")
        self.env.setdefault("LSAN_OPTIONS", "suppressions=" + os.path.join(SOURCE, "tests", "fuzz", "lsan.supp"))
        self.env.setdefault("UBSAN_OPTIONS", "print_stacktrace=1")
        self.env.setdefault("OMPI_MCA_plm_rsh_agent", "")  # no ssh probing for singletons
        self.cases, self.count = [], 0
        # A build without the FE model (GOUGE_WITH_CONTINUUM=OFF) has no fe and no compare
        # to fuzz: their cases are left out, and the summary says so.
        probe = subprocess.run([self.gouge, "fe", "--print-parameters"], capture_output=True, text=True, env=self.env)
        self.with_fe = probe.returncode == 0

    def path(self, *p):
        return os.path.join(self.work, *p)

    def new_out(self, kind):
        self.count += 1
        return self.path("cases", "%04d_%s" % (self.count, kind))

    # The inputs the cases corrupt or read: a finished small run, its fields and an FE run.
    def baseline(self):
        base = self.path("base")
        if os.path.exists(self.path("base", "done")):
            return
        shutil.rmtree(base, ignore_errors=True)
        os.makedirs(base)
        shutil.copy(os.path.join(SOURCE, "examples", "shear_cell_quick.prm"), self.path("base", "scene.prm"))
        shutil.copy(os.path.join(SOURCE, "examples", "shear_layer_fe_small.prm"), self.path("base", "fe.prm"))
        steps = [
            ["dem", self.path("base", "scene.prm"), "--output", self.path("base", "run")] + sets(SMALL_DEM),
            ["cg", self.path("base", "run", "run.h5"), "--no-vtk", "--bootstrap", "20", "--output",
             self.path("base", "cg")],
        ]
        if self.with_fe:
            steps.append(["fe", self.path("base", "fe.prm"), "--output", self.path("base", "fe")] + sets(SMALL_FE))
        for argv in steps:
            rc, out, err, _, timed_out = run(self.gouge, argv, 20 * self.args.timeout, self.env)
            if rc != 0:
                sys.exit("fuzz.py: the baseline failed (exit %s): %s\n%s" % (rc, shell_line(self.gouge, argv), err))
        open(self.path("base", "done"), "w").close()

    def inputs(self):
        return {"run": self.path("base", "run", "run.h5"), "fields": self.path("base", "cg", "fields.h5"),
                "fe": self.path("base", "fe", "fe.h5"), "scene": self.path("base", "scene.prm"),
                "fe_scene": self.path("base", "fe.prm")}

    # --- case makers ---------------------------------------------------------------
    def dem_set(self, overrides, name):
        out = self.new_out("dem")
        argv = ["dem", self.path("base", "scene.prm"), "--output", out, "--stop-after-steps", STEP_CAP]
        argv += sets(SMALL_DEM + overrides)
        self.cases.append(Case(name, "dem_set", argv, out))

    def fe_set(self, overrides, name):
        out = self.new_out("fe")
        argv = ["fe", self.path("base", "fe.prm"), "--output", out] + sets(SMALL_FE + overrides)
        self.cases.append(Case(name, "fe_set", argv, out))

    def dem_text(self, text, name):
        out = self.new_out("dem_text")
        os.makedirs(out, exist_ok=True)
        scene = os.path.join(out, "scene.prm")
        base = open(self.path("base", "scene.prm")).read()
        with open(scene, "w", errors="surrogateescape") as f:
            f.write(text.replace("{base}", base).replace("{self}", scene))
        argv = ["dem", scene, "--output", os.path.join(out, "run"), "--stop-after-steps", STEP_CAP]
        argv += sets(SMALL_DEM)
        self.cases.append(Case(name, "dem_text", argv, out))

    def flags(self, template, name):
        out = self.new_out(template[0])
        fill = dict(self.inputs(), out=out)
        argv = [a.format(**fill) if "{" in a and "}" in a and "\n" not in a else a for a in template]
        # An output folder that cannot be made is exit 1 by design (README, exit codes).
        unwritable = any(a == "--output" and b in ("/proc/gouge", "/dev/null", "") for a, b in zip(argv, argv[1:]))
        if template[0] == "dem" and "--stop-after-steps" not in argv:
            argv += ["--stop-after-steps", STEP_CAP] + sets(SMALL_DEM)
        if template[0] == "compare" and "--cross-cell" not in argv:
            argv += ["--cross-cell", "--gap-tolerance", "1"] if "--gap-tolerance" not in argv else ["--cross-cell"]
        if template[0] == "fe":
            argv += sets(SMALL_FE)
        if template[0] == "cg" and "--bootstrap" not in argv:
            argv += ["--bootstrap", "10"]  # the default 200 replicates take minutes under ASan
        self.cases.append(Case(name, "flags", argv, out, bad_input=not unwritable))

    def h5(self, file, where, action, value, name):
        out = self.new_out("h5")
        os.makedirs(out)
        sources = {"run.h5": ("base/run", "run.h5"), "checkpoint.h5": ("base/run", "checkpoint.h5"),
                   "fields.h5": ("base/cg", "fields.h5"), "fe.h5": ("base/fe", "fe.h5")}
        folder, f = sources[file]
        if file in ("run.h5", "checkpoint.h5"):
            # A run folder of its own, with both files, for cg and --resume.
            target_dir = os.path.join(out, "run")
            os.makedirs(target_dir)
            for g in ("run.h5", "checkpoint.h5", "used_parameters.prm"):
                shutil.copy(self.path("base", "run", g), target_dir)
        else:
            target_dir = out
            shutil.copy(self.path(folder, f), target_dir)
        target = os.path.join(target_dir, f)
        corrupt(target, where, action, value, self.rng)
        inputs = self.inputs()
        if file == "checkpoint.h5":
            argv = ["dem", self.path("base", "scene.prm"), "--output", target_dir, "--resume", "--stop-after-steps",
                    "300"] + sets(SMALL_DEM)
        elif file == "run.h5":
            argv = ["cg", target, "--no-vtk", "--bootstrap", "10", "--output", os.path.join(out, "cg")]
        elif file == "fields.h5":
            argv = ["compare", inputs["fe"], target, "--run", inputs["run"], "--cross-cell", "--gap-tolerance", "1",
                    "--replicates", "10", "--output", os.path.join(out, "compare")]
        else:
            argv = ["compare", target, inputs["fields"], "--run", inputs["run"], "--cross-cell", "--gap-tolerance",
                    "1", "--replicates", "10", "--output", os.path.join(out, "compare")]
        self.cases.append(Case(name, "h5", argv, out))

    # --- the corpus and the generated cases -----------------------------------------
    def make_cases(self):
        dem_entries = entries(subprocess.run([self.gouge, "dem", "--print-parameters"], capture_output=True,
                                             text=True, env=self.env).stdout)
        fe_entries = entries(subprocess.run([self.gouge, "fe", "--print-parameters"], capture_output=True,
                                            text=True, env=self.env).stdout)
        for o in corpus.DEM_SETS:
            self.dem_set(o, "corpus dem " + "; ".join(o))
        if fe_entries:
            for o in corpus.FE_SETS:
                self.fe_set(o, "corpus fe " + "; ".join(o))
        for t in corpus.DEM_TEXTS:
            self.dem_text(t, "corpus text %r" % t[:30])
        for t in corpus.FLAGS:
            if t[0] in ("fe", "compare") and not self.with_fe:
                continue
            self.flags(t, "corpus flags " + " ".join(t[:4]))
        for file, where, action, value in corpus.H5:
            if not self.with_fe and file in ("fe.h5", "fields.h5"):
                continue
            self.h5(file, where, action, value, "corpus h5 %s %s %s %s" % (file, where, action, value))

        rng, n = self.rng, self.args.cases
        makers = ["dem_set"] * 4 + ["fe_set"] * 2 * bool(fe_entries) + ["dem_text"] * 2 + ["flags"] * 3 + ["h5"] * 3
        for k in range(n):
            maker = rng.choice(makers)
            if maker in ("dem_set", "fe_set"):
                pool = dem_entries if maker == "dem_set" else fe_entries
                chosen = rng.sample(pool, rng.choice([1, 1, 2, 3]))
                overrides = [e + "=" + hostile_value(kind, rng) for e, kind in chosen]
                (self.dem_set if maker == "dem_set" else self.fe_set)(overrides, "gen %s %s" % (maker, overrides))
            elif maker == "dem_text":
                base = open(self.path("base", "scene.prm")).read()
                self.dem_text(mutate_text(base, rng), "gen dem_text #%d" % k)
            elif maker == "flags":
                self.flags(random_flags(rng, self.with_fe), "gen flags #%d" % k)
            else:
                file = rng.choice(["run.h5", "checkpoint.h5"] + ["fields.h5", "fe.h5"] * self.with_fe)
                with h5py.File(self.inputs_file(file), "r") as source:
                    where, action, value = random_corruption(source, rng)
                self.h5(file, where, action, value, "gen h5 %s %s %s %s" % (file, where, action, value))

    def inputs_file(self, file):
        return {"run.h5": self.path("base", "run", "run.h5"), "checkpoint.h5": self.path("base", "run", "checkpoint.h5"),
                "fields.h5": self.path("base", "cg", "fields.h5"), "fe.h5": self.path("base", "fe", "fe.h5")}[file]

    def run_all(self):
        start = time.time()
        results = []

        # The leak check of a command that initialises MPI (fe, compare) needs full stacks
        # to match OpenMPI's leaks (lsan.supp) and takes 8 times its run: the corpus's
        # cases have it, the generated ones of those two commands run without it.
        quick_env = dict(self.env, ASAN_OPTIONS=self.env["ASAN_OPTIONS"].replace("detect_leaks=1", "detect_leaks=0"))

        def one(case):
            before = h5_states(case.out)
            mpi = case.argv[0] in ("fe", "compare")
            env = quick_env if mpi and not case.name.startswith("corpus") else self.env
            # In the case's own folder: a relative output folder drawn as a flag value
            # ("--output 1x1") lands there, not in the caller's.
            os.makedirs(case.out, exist_ok=True)
            rc, out, err, seconds, timed_out = run(self.gouge, case.argv, self.args.timeout, env, cwd=case.out)
            return case, rc, err, seconds, judge(case, rc, err, timed_out, before)

        with concurrent.futures.ThreadPoolExecutor(self.args.jobs) as pool:
            for case, rc, err, seconds, problems in pool.map(one, self.cases):
                results.append({"name": case.name, "kind": case.kind, "exit": rc, "seconds": round(seconds, 2),
                                "problems": problems, "command": shell_line(self.gouge, case.argv),
                                "stderr_tail": err[-600:]})
                if problems:
                    print("FAIL %s: %s\n  %s\n  %s" % (case.name, "; ".join(problems), shell_line(self.gouge, case.argv),
                                                      err.strip().splitlines()[-1] if err.strip() else ""))
                if not problems and not self.args.keep:
                    shutil.rmtree(case.out, ignore_errors=True)
        with open(self.path("results.json"), "w") as f:
            json.dump(results, f, indent=1)
        return results, time.time() - start


def sets(overrides):
    out = []
    for o in overrides:
        out += ["--set", o]
    return out


def hostile_value(kind, rng):
    if kind == "int":
        return rng.choice(HOSTILE_INTS + HOSTILE_REALS[:6])
    if kind == "real":
        return rng.choice(HOSTILE_REALS)
    return rng.choice(["", "true", "false", "maybe", "1", "gaussian", "fixed", "free", "x" * 300, "a|b", "a;b"])


def mutate_text(text, rng):
    lines = text.splitlines()
    for _ in range(rng.randint(1, 4)):
        op = rng.choice(["drop", "dup", "swap", "truncate", "junk", "end", "bytes", "crlf", "long", "nul"])
        k = rng.randrange(len(lines)) if lines else 0
        if op == "drop" and lines:
            del lines[k]
        elif op == "dup" and lines:
            lines.insert(k, lines[k])
        elif op == "swap" and len(lines) > 1:
            j = rng.randrange(len(lines))
            lines[k], lines[j] = lines[j], lines[k]
        elif op == "truncate":
            joined = "\n".join(lines)
            lines = joined[:rng.randrange(len(joined) + 1)].splitlines()
        elif op == "junk":
            lines.insert(k, rng.choice(["set = 1", "subsection", "end", "set Density 1", "include", "include ",
                                        "subsection Material\n  set Density = -1\nend", "set x = = 2", "@@@"]))
        elif op == "end":
            lines.insert(k, "end")
        elif op == "bytes":
            lines.insert(k, "".join(chr(rng.randrange(1, 0x7f)) for _ in range(rng.randint(1, 80))))
        elif op == "crlf":
            lines = [l + "\r" for l in lines]
        elif op == "long":
            lines.insert(k, "  set Seed = " + "9" * rng.choice([20, 400, 5000]))
        elif op == "nul" and lines:
            lines[k] = lines[k][: len(lines[k]) // 2] + "\0" + lines[k][len(lines[k]) // 2:]
    return "\n".join(lines) + "\n"


def random_flags(rng, with_fe):
    command = rng.choice(["cg", "cg", "dem"] + ["compare", "fe"] * with_fe)
    if command == "cg":
        argv = ["cg", "{run}", "--no-vtk", "--output", "{out}"]
        pool = CG_FLAGS
    elif command == "dem":
        argv = ["dem", "{scene}", "--output", "{out}"]
        pool = DEM_FLAGS
    elif command == "compare":
        argv = ["compare", "{fe}", "{fields}", "--run", "{run}", "--output", "{out}", "--cross-cell"]
        pool = COMPARE_FLAGS
    else:
        argv = ["fe", "{fe_scene}", "--output", "{out}"]
        pool = ["--set", "--output"]
    for _ in range(rng.randint(1, 3)):
        flag = rng.choice(pool + ["--bogus", "--help"] * (rng.random() < 0.1))
        if flag == "--set":
            argv += [flag, rng.choice(["Loading/Load steps=-3", "Material=1", "=", "Material/Shear modulus",
                                       "Nope/Nothing=1", "Material/Shear modulus=1e308"])]
        elif flag == "--output" and command == "dem":
            argv += [flag, rng.choice(["/proc/gouge", "", "/dev/null", "{out}"])]
        elif rng.random() < 0.1:
            argv += [flag]  # a missing value
        else:
            argv += [flag, rng.choice(FLAG_VALUES)]
    return argv


def random_corruption(f, rng):
    """(path, action, value) of one corruption of an open file: an attribute or a dataset."""
    objects = []

    def visit(name, obj):
        objects.append((name, obj))

    f.visititems(visit)
    choices = [("@" + k, None) for k in f.attrs.keys()]
    for name, obj in objects:
        choices += [(name + "@" + k, obj) for k in obj.attrs.keys()]
        if isinstance(obj, h5py.Dataset):
            choices.append((name, obj))
    where, obj = rng.choice(choices)
    if "@" in where:
        return where, "set_attribute", rng.choice([-5, 0, 10**12, -(2**63), float("nan"), float("inf"), 1e308,
                                                   "garbage", ""])
    action = rng.choice(["nan", "inf", "truncate", "extend", "transpose", "set_value", "delete", "zeros", "bytes"])
    value = rng.choice([-1, 10**9, 2**31, 0]) if action == "set_value" else None
    return where, action, value


def corrupt(path, where, action, value, rng):
    if action == "bytes":  # the file itself, below HDF5: flipped bytes or a cut
        size = os.path.getsize(path)
        with open(path, "r+b") as f:
            if rng.random() < 0.5:
                f.truncate(rng.randrange(size))
            else:
                for _ in range(rng.randint(1, 20)):
                    f.seek(rng.randrange(size))
                    f.write(bytes([rng.randrange(256)]))
        return
    with h5py.File(path, "r+") as f:
        if "@" in where:
            obj_path, attr = where.split("@")
            obj = f[obj_path] if obj_path else f
            if isinstance(value, str):
                obj.attrs[attr] = value
            elif isinstance(value, float):
                obj.attrs[attr] = np.float64(value)
            else:
                obj.attrs[attr] = np.int64(value)
            return
        data = f[where][()]
        attrs = dict(f[where].attrs)
        if action == "delete":
            del f[where]
            return
        if action in ("nan", "inf"):
            if data.dtype.kind != "f":
                data = data.astype(np.float64)
            flat = data.reshape(-1)
            if flat.size:
                flat[rng.randrange(flat.size)] = np.nan if action == "nan" else np.inf
        elif action == "truncate":
            data = data[: max(0, (len(data) if data.ndim else 1) // 2)] if data.ndim else data
        elif action == "extend":
            data = np.concatenate([data, data[:3]]) if data.ndim else data
        elif action == "transpose":
            data = data.T if data.ndim == 2 else data.reshape(1, -1) if data.ndim == 1 else data
        elif action == "set_value":
            flat = data.reshape(-1)
            if flat.size:
                flat[rng.randrange(flat.size)] = value
        elif action == "zeros":
            data = np.zeros_like(data)
        del f[where]
        f.create_dataset(where, data=data)
        for k, v in attrs.items():
            f[where].attrs[k] = v


def main():
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--gouge", required=True)
    parser.add_argument("--work", default=None, help="working folder [a new temporary one]")
    parser.add_argument("--seed", type=int, default=1)
    parser.add_argument("--cases", type=int, default=150, help="generated cases beyond the corpus [150]")
    parser.add_argument("--jobs", type=int, default=2)
    parser.add_argument("--timeout", type=float, default=60, help="seconds per case [60]")
    parser.add_argument("--keep", action="store_true", help="keep every case's folder, not only the failing ones")
    args = parser.parse_args()
    f = Fuzzer(args)
    t0 = time.time()
    f.baseline()
    f.make_cases()
    results, seconds = f.run_all()
    failed = [r for r in results if r["problems"]]
    exits = {}
    for r in results:
        exits[r["exit"]] = exits.get(r["exit"], 0) + 1
    print("fuzz tier: %d cases (%d from the corpus), seed %d%s: %d failed; exits %s; %.0f s (baseline and cases %.0f s)"
          % (len(results), len(results) - args.cases, args.seed, "" if f.with_fe else ", without the FE model",
             len(failed),
             ", ".join("%s: %d" % (k, v) for k, v in sorted(exits.items(), key=lambda kv: str(kv[0]))),
             seconds, time.time() - t0))
    if not failed and not args.keep and args.work is None:
        shutil.rmtree(f.work, ignore_errors=True)
    else:
        print("results: %s" % os.path.join(f.work, "results.json"))
    sys.exit(1 if failed else 0)


if __name__ == "__main__":
    main()
